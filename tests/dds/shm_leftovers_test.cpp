// Runs after every DDS test (a ctest fixture cleanup): no Fast DDS
// shared-memory file may be left in /dev/shm that no live process uses.
// Leftovers found are reported, then removed so the next run starts clean.
#include <gtest/gtest.h>
#include <unistd.h>

#include "tests/support/dds_test_env.hpp"

namespace tandem::testing {
namespace {

TEST(SharedMemory, NoOrphanedFastDdsFilesInDevShm) {
  const auto orphans = orphaned_shm_files();
  std::string names;
  for (const auto& n : orphans) {
    names += n + " ";
    ::unlink(("/dev/shm/" + n).c_str());
  }
  EXPECT_TRUE(orphans.empty()) << "left in /dev/shm: " << names;
}

}  // namespace
}  // namespace tandem::testing
