// Breaks rule 'perception': an algorithm library includes a Fast DDS header.
#include <cmath>
#include <fastdds/dds/publisher/DataWriter.hpp>
