// libFuzzer target: any text as a scenario file (YAML), through the same
// loader sim_node, the runner and the tests use (sim/scenario.hpp, on
// shared/core/config_reader.hpp). A bad file must end in a ConfigError that
// names it, never in a crash, a hang or a sanitizer report.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "shared/core/config_reader.hpp"
#include "sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The loader reads a path: an in-memory file serves it.
  static const int fd = ::memfd_create("scenario_fuzz", 0);
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, data, size, 0) != static_cast<ssize_t>(size)) return 0;
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  try {
    const tandem::sim::Scenario s = tandem::sim::load_scenario(path);
    (void)s;
  } catch (const tandem::core::ConfigError&) {
    // refused with a message: what it is for (anything else escaping is a finding)
  }
  return 0;
}
