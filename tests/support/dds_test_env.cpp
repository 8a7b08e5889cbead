#include "tests/support/dds_test_env.hpp"

#include <dirent.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <set>

namespace tandem::testing {

dds::DdsConfig test_dds_config(int domain_id, const std::string& profile) {
  dds::DdsConfig config;
  config.domain_id = domain_id;
  config.profile = profile;
  return config;
}

namespace {

std::vector<std::string> list_dir(const std::string& dir) {
  std::vector<std::string> names;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (dirent* e = ::readdir(d)) {
      const std::string name = e->d_name;
      if (name != "." && name != "..") names.push_back(name);
    }
    ::closedir(d);
  }
  return names;
}

bool is_fastdds_shm(const std::string& name) {
  return name.rfind("fastrtps_", 0) == 0 || name.rfind("sem.fastrtps_", 0) == 0 ||
         name.rfind("fast_datasharing", 0) == 0;
}

// Every /dev/shm path some process has open (fd) or mapped (maps).
std::set<std::string> shm_paths_in_use() {
  std::set<std::string> used;
  for (const auto& pid : list_dir("/proc")) {
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string base = "/proc/" + pid;
    for (const auto& fd : list_dir(base + "/fd")) {
      char target[512];
      const ssize_t n = ::readlink((base + "/fd/" + fd).c_str(), target, sizeof(target) - 1);
      if (n > 0) {
        target[n] = '\0';
        used.insert(target);
      }
    }
    std::ifstream maps(base + "/maps");
    std::string line;
    while (std::getline(maps, line)) {
      const auto at = line.find("/dev/shm/");
      if (at != std::string::npos) used.insert(line.substr(at));
    }
  }
  return used;
}

}  // namespace

std::vector<std::string> orphaned_shm_files() {
  std::vector<std::string> orphans;
  const auto names = list_dir("/dev/shm");
  std::vector<std::string> candidates;
  for (const auto& n : names) {
    if (is_fastdds_shm(n)) candidates.push_back(n);
  }
  if (candidates.empty()) return orphans;
  const auto used = shm_paths_in_use();
  for (const auto& n : candidates) {
    const std::string path = "/dev/shm/" + n;
    if (used.count(path) == 0 && used.count(path + " (deleted)") == 0) orphans.push_back(n);
  }
  return orphans;
}

std::vector<std::string> shm_port_files(int domain_id) {
  // RTPS well-known ports: 7400 + 250 * domain + offsets below 250.
  const int first = 7400 + 250 * domain_id;
  std::vector<std::string> found;
  for (const auto& n : list_dir("/dev/shm")) {
    const auto at = n.find("fastrtps_port");
    if (at == std::string::npos) continue;
    const int port = std::atoi(n.c_str() + at + std::string("fastrtps_port").size());
    if (port >= first && port < first + 250) found.push_back(n);
  }
  return found;
}

std::string temp_path(const std::string& stem) {
  static std::atomic<int> counter{0};
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir ? dir : "/tmp") + "/tandem-test-" + std::to_string(::getpid()) + "-" +
         std::to_string(counter++) + "-" + stem;
}

}  // namespace tandem::testing
