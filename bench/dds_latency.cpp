// One-way DDS latency of ObstacleCloud (tandem/uav/obstacles) between two
// processes, through the project's own DDS layer (Participant, Writer, Reader,
// the obstacles QoS class), so the numbers are the ones the nodes get.
//
//   dds_latency [--samples 300] [--sizes 1000,20000,100000] [--rate-hz 20]
//               [--profile loopback[,udp_loopback]] [--domain ID]
//
// This process is the sender. For each profile it spawns itself
// (/proc/self/exe --role receiver) as the receiver, whose Reader callback
// takes the arrival time and stores it in a preallocated array (no I/O, no
// allocation on the timed path). The sender stamps header.stamp_ns with
// CLOCK_MONOTONIC right before write(); both ends share the host's monotonic
// clock, so arrival - stamp is the one-way latency, serialisation and
// deserialisation included. At the end the sender waits for every sample to
// be acknowledged, sends SIGTERM, and the receiver writes its records into a
// pipe that the sender reads to EOF. Both processes end normally, so Fast DDS
// removes its /dev/shm files.
//
// Not Google Benchmark: that library times code inside one process; here the
// two ends of a topic must be separate processes.

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>

#include "shared/dds/node_runtime.hpp"
#include "shared/dds/participant.hpp"
#include "shared/dds/reader.hpp"
#include "shared/dds/writer.hpp"
#include "tests/support/domain_lease.hpp"

extern char** environ;

namespace tandem {
namespace {

// ---------------------------------------------------------------- constants

// The largest domain id whose RTPS ports fit in 16 bits. Without --domain
// the sender leases a free one of testing::kFirstBenchDomain..
// kLastBenchDomain (tests/support/domain_lease.hpp).
constexpr int kMaxDomainId = 232;
static_assert(testing::kLastBenchDomain <= kMaxDomainId);

// The first samples of each size grow the writer's and reader's pools and
// touch fresh shared-memory buffers: they are sent but not counted.
constexpr int kWarmupSamples = 10;

constexpr int kDefaultSamples = 300;
constexpr double kDefaultRateHz = 20.0;  // the UAV's segmentation rate, roughly
constexpr double kMinRateHz = 0.1;
constexpr double kMaxRateHz = 1000.0;
// 16 B per point: 1e6 points is 16 MB, half the default shared-memory segment.
constexpr std::uint32_t kMaxPoints = 1'000'000;

// The receiver's end of the report pipe: the first descriptor after stdio.
constexpr int kReportFd = 3;
constexpr char kReadyByte = 'R';  // receiver -> sender: my reader has matched your writer

constexpr std::chrono::milliseconds kMatchTimeout{10'000};   // discovery takes ~10-100 ms here
constexpr std::chrono::milliseconds kReportTimeout{10'000};  // SIGTERM -> report and EOF
constexpr std::chrono::milliseconds kChildExitTimeout{5'000};
constexpr std::chrono::milliseconds kReapPoll{10};
constexpr double kAckTimeoutS = 5.0;      // every sample acknowledged before SIGTERM
constexpr double kReceiverSlackS = 30.0;  // receiver gives up this long after the expected end

// CDR encapsulation header in front of every serialised payload.
constexpr std::size_t kCdrEncapsulationBytes = 4;

// The deterministic point pattern: a grid of rows, clusters of consecutive points.
constexpr std::uint32_t kPointsPerRow = 1000;
constexpr std::uint32_t kPointsPerCluster = 100;
constexpr std::uint32_t kDepthLevels = 7;
constexpr float kGridStepM = 0.1f;
constexpr float kDepthStepM = 0.01f;
constexpr float kBaseDepthM = -1.0f;  // NED: 1 m above the water

constexpr std::int64_t kNsPerSecond = 1'000'000'000;
constexpr double kNsPerUs = 1'000.0;
constexpr double kBytesPerMiB = 1024.0 * 1024.0;
constexpr double kPercentiles[] = {50.0, 90.0, 99.0};
constexpr int kExitInterrupted = 130;  // the shell's 128 + SIGINT
constexpr int kExitNoMatch = 4;

const std::vector<std::string> kProfiles = {"loopback", "udp_loopback"};

// ---------------------------------------------------------------- helpers

class BenchError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// SIGINT/SIGTERM arrived while the sender was running.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal_number)
      : std::runtime_error(std::string("interrupted by ") + strsignal(signal_number)) {}
};

std::int64_t monotonic_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * kNsPerSecond + now.tv_nsec;
}

timespec to_timespec(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / kNsPerSecond);
  ts.tv_nsec = static_cast<long>(ns % kNsPerSecond);
  return ts;
}

sigset_t stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

// Blocks SIGINT/SIGTERM in the calling thread. Called before any DDS entity
// exists, so every Fast DDS thread inherits the mask and the signals are only
// ever consumed by sigtimedwait on the main thread: no handler, no async
// unwinding, and the DDS entities are always deleted in order.
void block_stop_signals() {
  const sigset_t set = stop_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

// Sleeps until `deadline_ns` (CLOCK_MONOTONIC); throws Interrupted when a stop
// signal comes first.
void sleep_until(std::int64_t deadline_ns) {
  const sigset_t set = stop_signals();
  for (;;) {
    const std::int64_t left = deadline_ns - monotonic_ns();
    if (left <= 0) return;
    const timespec timeout = to_timespec(left);
    const int signal_number = sigtimedwait(&set, nullptr, &timeout);
    if (signal_number > 0) throw Interrupted(signal_number);
    // -1 with EAGAIN (timed out) or EINTR: the loop checks the clock again.
  }
}

// False when the reading end is closed (the sender gave up: nothing to report
// to); throws on any other failure.
bool write_all(int fd, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = write(fd, bytes, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EPIPE) return false;
      throw BenchError(std::string("report pipe: ") + std::strerror(errno));
    }
    bytes += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// ---------------------------------------------------------------- the plan

// What both processes agree on: the sizes in order, and how many samples of
// each. Writer::write numbers samples 0, 1, 2, ... so the receiver derives the
// size a sample must have from its sequence number alone, even if one is lost.
struct Plan {
  std::vector<std::uint32_t> sizes;
  int samples = kDefaultSamples;

  std::uint32_t per_size() const { return static_cast<std::uint32_t>(kWarmupSamples + samples); }
  std::uint32_t total() const { return per_size() * static_cast<std::uint32_t>(sizes.size()); }
  std::size_t size_index(std::uint32_t sequence) const { return sequence / per_size(); }
  bool is_warmup(std::uint32_t sequence) const {
    return sequence % per_size() < static_cast<std::uint32_t>(kWarmupSamples);
  }
};

struct Point {
  float x, y, z;
  std::uint32_t cluster;
};

Point expected_point(std::uint32_t i) {
  return {static_cast<float>(i % kPointsPerRow) * kGridStepM, static_cast<float>(i / kPointsPerRow) * kGridStepM,
          kBaseDepthM - static_cast<float>(i % kDepthLevels) * kDepthStepM, i / kPointsPerCluster};
}

msg::ObstacleCloud make_cloud(std::uint32_t points) {
  msg::ObstacleCloud cloud;
  cloud.header().frame_id("world");
  cloud.header().vehicle_id("bench");
  cloud.source(msg::OBSTACLE_SOURCE_UAV_CAMERA);
  auto& xyz = cloud.points_xyz_m();
  auto& ids = cloud.cluster_ids();
  xyz.reserve(3 * std::size_t{points});
  ids.reserve(points);
  for (std::uint32_t i = 0; i < points; ++i) {
    const Point p = expected_point(i);
    xyz.insert(xyz.end(), {p.x, p.y, p.z});
    ids.push_back(p.cluster);
  }
  cloud.cluster_count(points == 0 ? 0 : (points - 1) / kPointsPerCluster + 1);
  return cloud;
}

// The point count must be exact; the values are spot-checked (first, middle,
// last point) so the callback stays O(1) beyond deserialisation.
bool cloud_is_valid(const msg::ObstacleCloud& cloud, std::uint32_t points) {
  const auto& xyz = cloud.points_xyz_m();
  const auto& ids = cloud.cluster_ids();
  if (ids.size() != points || xyz.size() != 3 * std::size_t{points}) return false;
  if (points == 0) return true;
  for (const std::uint32_t i : {0u, points / 2, points - 1}) {
    const Point p = expected_point(i);
    if (xyz[3 * i] != p.x || xyz[3 * i + 1] != p.y || xyz[3 * i + 2] != p.z || ids[i] != p.cluster) {
      return false;
    }
  }
  return true;
}

std::size_t payload_bytes(const msg::ObstacleCloud& cloud) {
  return msg::ObstacleCloud::getCdrSerializedSize(cloud) + kCdrEncapsulationBytes;
}

// One received sample, as the receiver sends it back (same binary both ends,
// so a raw struct is a fine wire format for a pipe).
struct ReceiverRecord {
  std::uint32_t sequence;
  std::uint32_t valid;  // 1: point count (and spot values) as the plan says
  std::int64_t latency_ns;
};
static_assert(std::is_trivially_copyable_v<ReceiverRecord>);

// The report after the ready byte: a header, then `records` records.
struct ReportHeader {
  std::uint64_t records;
  std::uint64_t dropped;  // arrived beyond the plan's total (none expected)
};
static_assert(std::is_trivially_copyable_v<ReportHeader>);

// ---------------------------------------------------------------- receiver

struct ReceiverOptions {
  int domain = -1;
  std::string profile;
  Plan plan;
  double rate_hz = kDefaultRateHz;
};

int run_receiver(const ReceiverOptions& options) {
  // A write to a pipe whose reader died must fail, not kill us before the
  // participant is deleted (that would leave files in /dev/shm).
  signal(SIGPIPE, SIG_IGN);
  // If the sender dies, we get SIGTERM and end cleanly too.
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  block_stop_signals();

  const Plan& plan = options.plan;
  std::vector<ReceiverRecord> records(plan.total());
  std::atomic<std::size_t> next_slot{0};

  {
    dds::DdsConfig config;
    config.domain_id = options.domain;
    config.profile = options.profile;
    dds::Participant participant("bench_receiver", config);

    // The timed path: clock first, then bookkeeping in preallocated memory.
    // fetch_add, because Fast DDS may call back from more than one receive
    // thread (one per transport).
    auto on_cloud = [&](const msg::ObstacleCloud& cloud, const eprosima::fastdds::dds::SampleInfo&) {
      const std::int64_t arrival_ns = monotonic_ns();
      const std::size_t slot = next_slot.fetch_add(1, std::memory_order_relaxed);
      if (slot >= records.size()) return;  // counted as dropped below
      const std::uint32_t sequence = cloud.header().sequence_number();
      const bool valid = sequence < plan.total() && cloud_is_valid(cloud, plan.sizes[plan.size_index(sequence)]);
      records[slot] = {sequence, valid ? 1u : 0u, arrival_ns - static_cast<std::int64_t>(cloud.header().stamp_ns())};
    };

    dds::Reader<msg::ObstacleCloud> reader(participant, dds::topics::kObstacles, on_cloud);
    if (!reader.wait_for_writers(1, kMatchTimeout)) {
      std::fprintf(stderr, "dds_latency receiver: no writer matched on domain %d\n", options.domain);
      return kExitNoMatch;
    }
    if (!write_all(kReportFd, &kReadyByte, sizeof kReadyByte)) return dds::kExitOk;  // sender gone

    // Wait for the sender's SIGTERM; the timeout only guards against a sender
    // that vanished without it.
    const double expected_s = plan.total() / options.rate_hz + kReceiverSlackS;
    const timespec timeout = to_timespec(static_cast<std::int64_t>(expected_s * kNsPerSecond));
    const sigset_t set = stop_signals();
    while (sigtimedwait(&set, nullptr, &timeout) < 0 && errno == EINTR) {
    }
  }  // reader, then participant deleted: no callback runs any more

  const std::size_t arrived = next_slot.load();
  const ReportHeader header{std::min(arrived, records.size()), arrived > records.size() ? arrived - records.size() : 0};
  // A closed pipe here means the sender was interrupted and no longer waits
  // for the report: still a clean exit.
  if (write_all(kReportFd, &header, sizeof header)) {
    write_all(kReportFd, records.data(), header.records * sizeof(ReceiverRecord));
  }
  close(kReportFd);
  return dds::kExitOk;
}

// ---------------------------------------------------------------- sender side

// This very binary, by its real path (the receiver then shows up in ps and
// ss as dds_latency, not as "exe"); /proc/self/exe when it was replaced on disk.
std::string self_executable() {
  constexpr const char* kSelf = "/proc/self/exe";
  std::vector<char> buffer(PATH_MAX + 1);
  const ssize_t n = readlink(kSelf, buffer.data(), buffer.size() - 1);
  if (n <= 0) return kSelf;
  const std::string path(buffer.data(), static_cast<std::size_t>(n));
  return access(path.c_str(), X_OK) == 0 ? path : kSelf;
}

// The receiver process: spawned, then asked for its report, always reaped.
class ReceiverProcess {
 public:
  explicit ReceiverProcess(const std::vector<std::string>& args) {
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) throw BenchError(std::string("pipe: ") + std::strerror(errno));
    read_fd_ = fds[0];
    int write_fd = fds[1];
    // dup2 onto the same number would keep O_CLOEXEC: move it out of the way.
    if (write_fd == kReportFd) {
      write_fd = fcntl(fds[1], F_DUPFD_CLOEXEC, kReportFd + 1);
      close(fds[1]);
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, write_fd, kReportFd);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    // The child inherits the blocked SIGINT/SIGTERM: it waits for them with
    // sigtimedwait, so there is no window where one kills it mid-setup.
    const std::string path = self_executable();
    const int rc = posix_spawn(&pid_, path.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(write_fd);  // ours: EOF arrives when the child closes its copy
    if (rc != 0) {
      pid_ = -1;
      close(read_fd_);
      throw BenchError(std::string("cannot spawn the receiver: ") + std::strerror(rc));
    }
  }

  ~ReceiverProcess() {
    // Closed first: a receiver already writing its report gets EPIPE and
    // exits instead of blocking on a full pipe nobody reads.
    close(read_fd_);
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      if (!reap(kChildExitTimeout)) {
        std::fprintf(stderr, "dds_latency: receiver %d ignored SIGTERM, killing it (check /dev/shm)\n",
                     static_cast<int>(pid_));
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
      }
    }
  }
  ReceiverProcess(const ReceiverProcess&) = delete;
  ReceiverProcess& operator=(const ReceiverProcess&) = delete;

  // True once the receiver says its reader has matched our writer.
  bool wait_ready(std::chrono::milliseconds timeout) {
    pollfd p{read_fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(timeout.count())) != 1) return false;
    char byte = 0;
    return read(read_fd_, &byte, 1) == 1 && byte == kReadyByte;
  }

  // SIGTERM, then the whole report up to EOF, then the exit status.
  std::string finish() {
    kill(pid_, SIGTERM);
    std::string report;
    const auto until = std::chrono::steady_clock::now() + kReportTimeout;
    char buffer[1 << 16];
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
      pollfd p{read_fd_, POLLIN, 0};
      if (left.count() <= 0 || poll(&p, 1, static_cast<int>(left.count())) != 1) {
        throw BenchError("the receiver's report did not arrive in time");
      }
      const ssize_t n = read(read_fd_, buffer, sizeof buffer);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      report.append(buffer, static_cast<std::size_t>(n));
    }
    const std::optional<int> status = reap(kChildExitTimeout);
    if (!status) throw BenchError("the receiver did not exit after its report");
    if (!WIFEXITED(*status) || WEXITSTATUS(*status) != dds::kExitOk) {
      throw BenchError("the receiver failed (wait status " + std::to_string(*status) + ")");
    }
    return report;
  }

 private:
  std::optional<int> reap(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      int status = 0;
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_ || (r < 0 && errno == ECHILD)) {
        pid_ = -1;
        return status;
      }
      if (std::chrono::steady_clock::now() > until) return std::nullopt;
      std::this_thread::sleep_for(kReapPoll);
    }
  }

  pid_t pid_ = -1;
  int read_fd_ = -1;
};

struct Row {
  std::string profile;
  std::uint32_t points = 0;
  std::size_t payload_bytes = 0;
  int sent = 0;            // measured samples write() accepted
  int write_failures = 0;  // measured samples write() refused
  int received = 0;
  int mismatches = 0;
  std::vector<double> latencies_us;
};

std::string join(const std::vector<std::string>& words, const char* separator) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : separator) + w;
  return out;
}

std::vector<Row> run_profile(const std::string& profile, const Plan& plan, int domain, double rate_hz) {
  std::vector<std::string> sizes_text;
  for (const auto s : plan.sizes) sizes_text.push_back(std::to_string(s));
  ReceiverProcess receiver({"dds_latency", "--role", "receiver", "--domain", std::to_string(domain), "--profile",
                            profile, "--sizes", join(sizes_text, ","), "--samples", std::to_string(plan.samples),
                            "--rate-hz", std::to_string(rate_hz)});

  std::vector<Row> rows(plan.sizes.size());
  {
    dds::DdsConfig config;  // the nodes' defaults: 32 MiB shared-memory segment
    config.domain_id = domain;
    config.profile = profile;
    dds::Participant participant("bench_sender", config);
    dds::Writer<msg::ObstacleCloud> writer(participant, dds::topics::kObstacles);
    // Both directions of discovery: the receiver has seen our writer, and we
    // have seen its reader. Samples written before that would be lost
    // (volatile), and warm-up only covers so much.
    if (!receiver.wait_ready(kMatchTimeout) || !writer.wait_for_readers(1, kMatchTimeout)) {
      throw BenchError("the receiver did not match on domain " + std::to_string(domain));
    }

    const auto period_ns = static_cast<std::int64_t>(std::llround(kNsPerSecond / rate_hz));
    std::int64_t next_ns = monotonic_ns();
    for (std::size_t s = 0; s < plan.sizes.size(); ++s) {
      msg::ObstacleCloud cloud = make_cloud(plan.sizes[s]);
      rows[s].profile = profile;
      rows[s].points = plan.sizes[s];
      rows[s].payload_bytes = payload_bytes(cloud);
      for (std::uint32_t i = 0; i < plan.per_size(); ++i) {
        next_ns += period_ns;
        sleep_until(next_ns);
        cloud.header().stamp_ns(static_cast<std::uint64_t>(monotonic_ns()));
        const bool accepted = writer.write(cloud);
        if (i >= static_cast<std::uint32_t>(kWarmupSamples)) {
          ++(accepted ? rows[s].sent : rows[s].write_failures);
        }
        // A write slower than the period: start the next period from now
        // rather than sending a burst to catch up.
        next_ns = std::max(next_ns, monotonic_ns());
      }
    }
    // Reliable QoS: every sample reaches the reader unless this times out.
    writer.native()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(kAckTimeoutS));
  }

  const std::string report = receiver.finish();
  ReportHeader header{};
  if (report.size() < sizeof header) throw BenchError("the receiver's report is truncated");
  std::memcpy(&header, report.data(), sizeof header);
  if (report.size() != sizeof header + header.records * sizeof(ReceiverRecord)) {
    throw BenchError("the receiver's report has the wrong size");
  }
  if (header.dropped > 0) {
    std::fprintf(stderr, "dds_latency: %llu samples beyond the plan arrived\n",
                 static_cast<unsigned long long>(header.dropped));
  }
  for (std::uint64_t k = 0; k < header.records; ++k) {
    ReceiverRecord r{};
    std::memcpy(&r, report.data() + sizeof header + k * sizeof r, sizeof r);
    if (r.sequence >= plan.total() || plan.is_warmup(r.sequence)) continue;
    Row& row = rows[plan.size_index(r.sequence)];
    ++row.received;
    if (!r.valid) ++row.mismatches;
    row.latencies_us.push_back(static_cast<double>(r.latency_ns) / kNsPerUs);
  }
  return rows;
}

// Nearest-rank percentile of sorted values.
double percentile(const std::vector<double>& sorted, double p) {
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(sorted.size())));
  return sorted[std::max<std::size_t>(rank, 1) - 1];
}

void print_table(std::vector<Row>& rows, const std::string& command, int domain, bool domain_locked, double rate_hz) {
  std::printf(
      "\nOne-way DDS latency, %s (ObstacleCloud, QoS class %s), %.3g Hz, "
      "%d warm-up samples per size discarded, latencies in microseconds\n",
      dds::topics::kObstacles.name, dds::to_string(dds::topics::kObstacles.qos), rate_hz, kWarmupSamples);
  std::printf("%-13s %7s %10s %11s %5s %10s %10s %10s %10s\n", "profile", "points", "payload_B", "recv/sent", "bad",
              "p50_us", "p90_us", "p99_us", "max_us");
  for (auto& row : rows) {
    std::sort(row.latencies_us.begin(), row.latencies_us.end());
    char counts[32];
    std::snprintf(counts, sizeof counts, "%d/%d", row.received, row.sent);
    std::printf("%-13s %7u %10zu %11s %5d", row.profile.c_str(), row.points, row.payload_bytes, counts, row.mismatches);
    if (row.latencies_us.empty()) {
      std::printf(" %10s %10s %10s %10s\n", "-", "-", "-", "-");
    } else {
      for (const double p : kPercentiles) std::printf(" %10.1f", percentile(row.latencies_us, p));
      std::printf(" %10.1f\n", row.latencies_us.back());
    }
    if (row.write_failures > 0) {
      std::printf("  (%d writes refused by the middleware)\n", row.write_failures);
    }
  }
  std::printf("command: %s  [domain %d%s, shared-memory segment %.0f MiB]\n", command.c_str(), domain,
              domain_locked ? " (locked)" : " (given)", dds::DdsConfig{}.shm_segment_bytes / kBytesPerMiB);
}

// ---------------------------------------------------------------- main

int main_impl(int argc, char** argv) {
  CLI::App app{"One-way DDS latency of ObstacleCloud between two processes"};
  std::string role = "sender";
  int domain = -1;
  Plan plan;
  plan.sizes = {1000, 20000, 100000};
  double rate_hz = kDefaultRateHz;
  std::vector<std::string> profiles = {"loopback"};

  app.add_option("--domain", domain, "DDS domain id (default: the first free one of 200..232, locked)")
      ->check(CLI::Range(0, kMaxDomainId));
  app.add_option("--samples", plan.samples, "measured samples per size")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--sizes", plan.sizes, "points per sample, comma-separated")
      ->delimiter(',')
      ->check(CLI::Range(std::uint32_t{1}, kMaxPoints))
      ->capture_default_str();
  app.add_option("--rate-hz", rate_hz, "samples per second")
      ->check(CLI::Range(kMinRateHz, kMaxRateHz))
      ->capture_default_str();
  app.add_option("--profile", profiles, "loopback (UDP 127.0.0.1 + shared memory) and/or udp_loopback, comma-separated")
      ->delimiter(',')
      ->check(CLI::IsMember(kProfiles))
      ->capture_default_str();
  // Internal: how the sender starts the other end.
  app.add_option("--role", role)->check(CLI::IsMember({"sender", "receiver"}))->group("");
  CLI11_PARSE(app, argc, argv);

  if (role == "receiver") {
    return dds::run_guarded("dds_latency receiver", [&]() -> int {
      if (domain < 0 || profiles.size() != 1) throw BenchError("the receiver needs --domain and one --profile");
      return run_receiver({domain, profiles.front(), plan, rate_hz});
    });
  }

  return dds::run_guarded("dds_latency", [&]() -> int {
    block_stop_signals();  // before the first DDS thread: see block_stop_signals
    std::optional<testing::DomainLease> lock;
    if (domain < 0) {
      lock.emplace(testing::kFirstBenchDomain, testing::kLastBenchDomain);
      domain = lock->id();
    }
    std::vector<std::string> words(argv, argv + argc);
    std::vector<Row> rows;
    try {
      for (const auto& profile : profiles) {
        std::fprintf(stderr, "dds_latency: %s, domain %d, %u samples per size...\n", profile.c_str(), domain,
                     plan.per_size());
        for (auto& row : run_profile(profile, plan, domain, rate_hz)) rows.push_back(std::move(row));
      }
    } catch (const Interrupted& e) {
      std::fprintf(stderr, "dds_latency: %s\n", e.what());
      return kExitInterrupted;
    }
    print_table(rows, join(words, " "), domain, lock.has_value(), rate_hz);
    return dds::kExitOk;
  });
}

}  // namespace
}  // namespace tandem

int main(int argc, char** argv) { return tandem::main_impl(argc, argv); }
