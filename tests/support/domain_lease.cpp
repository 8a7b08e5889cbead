#include "tests/support/domain_lease.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <stdexcept>

namespace tandem::testing {

namespace {

constexpr const char* kLockPrefix = "/tmp/tandem-dds-domain-";
constexpr const char* kLockSuffix = ".lock";

}  // namespace

std::string DomainLease::lock_path(int domain_id) { return kLockPrefix + std::to_string(domain_id) + kLockSuffix; }

DomainLease::DomainLease(int first, int last) {
  for (int id = first; id <= last; ++id) {
    const int fd = ::open(lock_path(id).c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      id_ = id;
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw std::runtime_error("no free DDS domain id in [" + std::to_string(first) + ", " + std::to_string(last) +
                           "]: every " + kLockPrefix + "<id>" + kLockSuffix + " is held");
}

DomainLease::~DomainLease() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace tandem::testing
