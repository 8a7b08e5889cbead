# The lock on a free DDS domain id that the DDS tests and the benchmarks
# share (domain_lease.hpp). POSIX only: no DDS, no test framework, so
# bench/CMakeLists.txt can add this folder when the tests are not built.
add_library(tandem_domain_lease STATIC domain_lease.cpp)
target_include_directories(tandem_domain_lease PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tandem_domain_lease PRIVATE tandem_warnings)
