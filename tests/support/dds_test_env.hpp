// What DDS tests need to run side by side without crossing: a domain id no
// other test holds, and a check that nothing is left in /dev/shm.
#pragma once

#include <string>
#include <vector>

#include "shared/dds/participant.hpp"

namespace tandem::testing {

// Holds an exclusive lock on one domain id from [first, last] for its
// lifetime (a lock file per id in /tmp), so tests running in parallel, or two
// test runs at once, never share a domain.
class DomainLease {
 public:
  explicit DomainLease(int first = 100, int last = 199);
  ~DomainLease();
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  int id() const { return id_; }

 private:
  int id_ = -1;
  int fd_ = -1;
};

// A loopback DdsConfig on `domain_id` (the default profile of every node).
dds::DdsConfig test_dds_config(int domain_id, const std::string& profile = "loopback");

// Fast DDS shared-memory files in /dev/shm that no running process has open
// or mapped: what a crashed or killed participant leaves behind.
std::vector<std::string> orphaned_shm_files();

// Shared-memory port files of `domain_id` (fastrtps_port<N> with N in the
// domain's port range) that still exist.
std::vector<std::string> shm_port_files(int domain_id);

// A unique file name under the test's temporary directory.
std::string temp_path(const std::string& stem);

}  // namespace tandem::testing
