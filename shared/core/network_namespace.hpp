// Whether this process sees no network interface but loopback: how the
// loopback-only defaults and the tests that need a namespace of their own
// (`unshare -n`) tell where they run. /proc/net/dev is per network
// namespace (/sys/class/net is not).
#pragma once

#include <fstream>
#include <string>

namespace tandem::core {

inline bool only_loopback_in_this_network_namespace() {
  std::ifstream dev("/proc/net/dev");
  std::string line;
  int interfaces = 0;
  bool only_lo = true;
  for (int n = 0; std::getline(dev, line); ++n) {
    if (n < 2) continue;  // two header lines
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string iface = line.substr(0, colon);
    iface.erase(0, iface.find_first_not_of(' '));
    ++interfaces;
    if (iface != "lo") only_lo = false;
  }
  return interfaces > 0 && only_lo;
}

}  // namespace tandem::core
