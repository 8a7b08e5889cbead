// What DDS tests need to run side by side without crossing: a domain id no
// other test holds (DomainLease, tests/support/domain_lease.hpp), and a check
// that nothing is left in /dev/shm.
#pragma once

#include <string>
#include <vector>

#include "shared/dds/participant.hpp"
#include "tests/support/domain_lease.hpp"

namespace tandem::testing {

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
