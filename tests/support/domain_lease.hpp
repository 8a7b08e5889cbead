// A DDS domain id that no other test or benchmark holds, for as long as the
// lease lives: an exclusive flock on /tmp/tandem-dds-domain-<id>.lock, so
// tests running in parallel, two test runs at once, and the benchmarks never
// share a domain. No DDS code: the benchmarks link it without the tests.
#pragma once

#include <string>

namespace tandem::testing {

// The ranges the lessees keep to (any process may lock any id; these keep
// them from queueing behind each other).
inline constexpr int kFirstTestDomain = 100;
inline constexpr int kLastTestDomain = 199;
inline constexpr int kFirstBenchDomain = 200;
inline constexpr int kLastBenchDomain = 232;  // the last id whose RTPS ports fit in 16 bits

class DomainLease {
 public:
  // Locks the first free id of [first, last]. Throws std::runtime_error
  // when every one is held.
  explicit DomainLease(int first = kFirstTestDomain, int last = kLastTestDomain);
  // Releases the lock (closing the descriptor does; so does the process's end).
  ~DomainLease();
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;

  int id() const { return id_; }

  // The lock file of `domain_id`.
  static std::string lock_path(int domain_id);

 private:
  int id_ = -1;
  int fd_ = -1;
};

}  // namespace tandem::testing
