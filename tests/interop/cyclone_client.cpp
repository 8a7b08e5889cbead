// A third party on Tandem's domain, written on Cyclone DDS's C API with types
// idlc generated from the same idl/ files as Fast DDS's (docs/cyclone_dds.md).
//
// It reads tandem/usv/state, tandem/usv/plan and tandem/status, publishes a
// NodeStatus of its own ("cyclone_client", 4 Hz, MANUAL_BY_TOPIC liveliness),
// sends usv_node a MissionGoal once usv_node is up, and exits 0 once all of
// this has happened: a VesselState read, a NodeStatus read from every
// expected peer, every peer's status reader matched, and a Trajectory for its
// goal received. Exit status 1: not all of it within --timeout-s; 2: bad use.
//
//   CYCLONEDDS_URI=file://$PWD/tests/interop/cyclone_loopback.xml
//   cyclone_client --domain <id> [--timeout-s 90] [--goal-id 4242]
//                  [--goal-x 68 --goal-y 52] [--peers sim_node,uav_node,usv_node]
//
// Cyclone 0.10 binds its sockets to every address, so the client runs only in
// a network namespace with nothing but loopback (unshare -n).
#include <dds/dds.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "MessageHeader.h"
#include "MissionGoal.h"
#include "NodeStatus.h"
#include "Trajectory.h"
#include "VesselState.h"
#include "shared/core/network_namespace.hpp"

namespace {

constexpr const char* kNodeName = "cyclone_client";
constexpr dds_duration_t kLivelinessLease = DDS_SECS(1);  // Tandem's liveliness_lease_s (shared/dds/qos.hpp)
constexpr std::chrono::milliseconds kStatusPeriod{250};   // 4 Hz, well inside the lease

volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct Options {
  int domain = -1;
  double timeout_s = 90.0;
  std::uint32_t goal_id = 4242;
  double goal_x_m = 68.0;  // 2 m short of the default scenario's goal (config/scenarios/paper.yaml)
  double goal_y_m = 52.0;
  std::vector<std::string> peers{"usv_node"};
};

void usage() {
  std::fprintf(stderr,
               "usage: cyclone_client --domain <id> [--timeout-s S] [--goal-id N] [--goal-x M] [--goal-y M]\n"
               "                      [--peers name,name,...]\n"
               "  (CYCLONEDDS_URI must name the loopback configuration; run inside unshare -n)\n");
}

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) return false;
    const std::string value = argv[++i];
    char* end = nullptr;
    if (arg == "--domain") {
      o.domain = static_cast<int>(std::strtol(value.c_str(), &end, 10));
    } else if (arg == "--timeout-s") {
      o.timeout_s = std::strtod(value.c_str(), &end);
    } else if (arg == "--goal-id") {
      o.goal_id = static_cast<std::uint32_t>(std::strtoul(value.c_str(), &end, 10));
    } else if (arg == "--goal-x") {
      o.goal_x_m = std::strtod(value.c_str(), &end);
    } else if (arg == "--goal-y") {
      o.goal_y_m = std::strtod(value.c_str(), &end);
    } else if (arg == "--peers") {
      o.peers.clear();
      std::stringstream names(value);
      for (std::string name; std::getline(names, name, ',');) {
        if (!name.empty()) o.peers.push_back(name);
      }
      end = nullptr;
      continue;
    } else {
      return false;
    }
    if (end == nullptr || *end != '\0') return false;
  }
  return o.domain >= 0 && o.domain <= 232 && o.timeout_s > 0.0;
}

// Unix time (CLOCK_REALTIME) in nanoseconds: the mission clock of a node on
// wall time (idl/MessageHeader.idl).
std::uint64_t unix_now_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}

char* text(const char* s) { return const_cast<char*>(s); }  // the generated C types hold char*

const char* str(const char* s) { return s != nullptr ? s : ""; }

// The QoS of Tandem's classes (shared/dds/qos.cpp) that the client uses.
enum class QosClass { kState, kLatched, kStatus };

dds_qos_t* make_qos(QosClass c) {
  dds_qos_t* qos = dds_create_qos();
  switch (c) {
    case QosClass::kState:  // best-effort, volatile, keep-last 1
      dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
      break;
    case QosClass::kLatched:  // reliable, transient-local, keep-last 2
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 2);
      break;
    case QosClass::kStatus:  // reliable, transient-local, keep-last 1, MANUAL_BY_TOPIC liveliness, 1 s
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_liveliness(qos, DDS_LIVELINESS_MANUAL_BY_TOPIC, kLivelinessLease);
      break;
  }
  // Not the client's own samples: only Tandem's endpoints match.
  dds_qset_ignorelocal(qos, DDS_IGNORELOCAL_PARTICIPANT);
  return qos;
}

// The data representations an entity uses (writer) or accepts (reader), as
// "XCDR1,XCDR2"; `first` gets the first (a writer's is what it writes).
std::string representations(dds_entity_t entity, dds_data_representation_id_t& first) {
  dds_qos_t* qos = dds_create_qos();
  std::string names;
  first = -1;
  uint32_t n = 0;
  dds_data_representation_id_t* values = nullptr;
  if (dds_get_qos(entity, qos) == DDS_RETCODE_OK && dds_qget_data_representation(qos, &n, &values)) {
    for (uint32_t i = 0; i < n; ++i) {
      if (i == 0) first = values[i];
      names += (i ? "," : "");
      names += values[i] == DDS_DATA_REPRESENTATION_XCDR1   ? "XCDR1"
               : values[i] == DDS_DATA_REPRESENTATION_XCDR2 ? "XCDR2"
                                                            : std::to_string(values[i]);
    }
    dds_free(values);
  }
  dds_delete_qos(qos);
  return names.empty() ? "none" : names;
}

bool accepts(dds_entity_t reader, dds_data_representation_id_t id) {
  dds_qos_t* qos = dds_create_qos();
  bool found = false;
  uint32_t n = 0;
  dds_data_representation_id_t* values = nullptr;
  if (dds_get_qos(reader, qos) == DDS_RETCODE_OK && dds_qget_data_representation(qos, &n, &values)) {
    for (uint32_t i = 0; i < n; ++i) found = found || values[i] == id;
    dds_free(values);
  }
  dds_delete_qos(qos);
  return found;
}

// Takes every sample waiting on `reader` (loaned) and hands the valid ones to `f`.
template <class Msg, class F>
void take_all(dds_entity_t reader, F&& f) {
  constexpr int kBatch = 16;
  for (;;) {
    void* samples[kBatch] = {nullptr};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n <= 0) return;
    for (int i = 0; i < n; ++i) {
      if (infos[i].valid_data) f(*static_cast<const Msg*>(samples[i]));
    }
    dds_return_loan(reader, samples, n);
    if (n < kBatch) return;
  }
}

const char* health_name(tandem_msg_Health h) {
  switch (h) {
    case tandem_msg_HEALTH_OK:
      return "OK";
    case tandem_msg_HEALTH_WARN:
      return "WARN";
    case tandem_msg_HEALTH_ERROR:
      return "ERROR";
  }
  return "?";
}

// Fails with a message naming the call when a Cyclone call returned an error.
dds_entity_t check(dds_entity_t e, const char* what) {
  if (e < 0) {
    std::fprintf(stderr, "cyclone_client: %s failed: %s\n", what, dds_strretcode(e));
    std::exit(2);
  }
  return e;
}

int run(const Options& o) {
  const auto start = std::chrono::steady_clock::now();
  const std::uint64_t start_ns = unix_now_ns();
  const dds_entity_t participant = check(dds_create_participant(o.domain, nullptr, nullptr), "dds_create_participant");
  std::printf("cyclone_client: Cyclone DDS participant on domain %d\n", o.domain);

  const dds_entity_t state_topic =
      check(dds_create_topic(participant, &tandem_msg_VesselState_desc, "tandem/usv/state", nullptr, nullptr),
            "topic tandem/usv/state");
  const dds_entity_t plan_topic =
      check(dds_create_topic(participant, &tandem_msg_Trajectory_desc, "tandem/usv/plan", nullptr, nullptr),
            "topic tandem/usv/plan");
  const dds_entity_t status_topic =
      check(dds_create_topic(participant, &tandem_msg_NodeStatus_desc, "tandem/status", nullptr, nullptr),
            "topic tandem/status");
  const dds_entity_t goal_topic =
      check(dds_create_topic(participant, &tandem_msg_MissionGoal_desc, "tandem/usv/goal", nullptr, nullptr),
            "topic tandem/usv/goal");

  dds_qos_t* state_qos = make_qos(QosClass::kState);
  dds_qos_t* latched_qos = make_qos(QosClass::kLatched);
  dds_qos_t* status_qos = make_qos(QosClass::kStatus);
  const dds_entity_t state_reader =
      check(dds_create_reader(participant, state_topic, state_qos, nullptr), "reader tandem/usv/state");
  const dds_entity_t plan_reader =
      check(dds_create_reader(participant, plan_topic, latched_qos, nullptr), "reader tandem/usv/plan");
  const dds_entity_t status_reader =
      check(dds_create_reader(participant, status_topic, status_qos, nullptr), "reader tandem/status");
  const dds_entity_t goal_writer =
      check(dds_create_writer(participant, goal_topic, latched_qos, nullptr), "writer tandem/usv/goal");
  const dds_entity_t status_writer =
      check(dds_create_writer(participant, status_topic, status_qos, nullptr), "writer tandem/status");
  dds_delete_qos(state_qos);
  dds_delete_qos(latched_qos);
  dds_delete_qos(status_qos);

  // Fast DDS 2.9 writes and reads XCDR1 (and announces no type information):
  // Cyclone's default for @final types must be the same.
  bool representation_ok = true;
  using Named = std::pair<const char*, dds_entity_t>;
  for (const auto& [name, writer] : {Named{"tandem/usv/goal", goal_writer}, Named{"tandem/status", status_writer}}) {
    dds_data_representation_id_t first = -1;
    const std::string all = representations(writer, first);
    std::printf("cyclone_client: writer %s writes %s (its QoS lists %s)\n", name,
                first == DDS_DATA_REPRESENTATION_XCDR1 ? "XCDR1" : "not XCDR1", all.c_str());
    representation_ok = representation_ok && first == DDS_DATA_REPRESENTATION_XCDR1;
  }
  for (const auto& [name, reader] : {Named{"tandem/usv/state", state_reader}, Named{"tandem/usv/plan", plan_reader},
                                     Named{"tandem/status", status_reader}}) {
    dds_data_representation_id_t first = -1;
    const std::string all = representations(reader, first);
    std::printf("cyclone_client: reader %s accepts %s\n", name, all.c_str());
    representation_ok = representation_ok && accepts(reader, DDS_DATA_REPRESENTATION_XCDR1);
  }
  if (!representation_ok) {
    std::printf("cyclone_client: FAIL: Cyclone's data representation is not Fast DDS's XCDR1\n");
    dds_delete(participant);
    return 1;
  }

  std::uint64_t states = 0;
  std::uint64_t plans = 0;
  std::uint64_t plans_for_goal = 0;
  std::map<std::string, std::uint64_t> statuses;  // per node
  std::map<std::string, std::string> last_state;  // per node: what was last printed
  bool goal_sent = false;
  std::uint32_t status_sequence = 0;
  std::uint32_t goals_sequence = 0;
  auto next_status = std::chrono::steady_clock::now();
  const auto deadline = start + std::chrono::duration<double>(o.timeout_s);
  const std::set<std::string> expected(o.peers.begin(), o.peers.end());

  auto peers_seen = [&] {
    for (const auto& p : expected) {
      if (!statuses.count(p)) return false;
    }
    return true;
  };
  auto status_readers = [&] {
    dds_publication_matched_status_t m{};
    dds_get_publication_matched_status(status_writer, &m);
    return m.current_count;
  };
  auto done = [&] {
    return goal_sent && states > 0 && plans_for_goal > 0 && peers_seen() && status_readers() >= expected.size();
  };

  while (!g_stop && !done() && std::chrono::steady_clock::now() < deadline) {
    take_all<tandem_msg_VesselState>(state_reader, [&](const tandem_msg_VesselState& s) {
      if (states++ == 0) {
        std::printf(
            "cyclone_client: VesselState from %s (frame %s): x %.2f m, y %.2f m, psi %.3f rad, u %.2f m/s, "
            "stamp %llu ns\n",
            str(s.header.vehicle_id), str(s.header.frame_id), s.x_m, s.y_m, s.psi_rad, s.u_mps,
            static_cast<unsigned long long>(s.header.stamp_ns));
      }
    });
    take_all<tandem_msg_NodeStatus>(status_reader, [&](const tandem_msg_NodeStatus& s) {
      const std::string name = str(s.node_name);
      ++statuses[name];
      const std::string line = std::string(str(s.state)) + " " + health_name(s.health);
      if (last_state[name] != line) {
        last_state[name] = line;
        std::printf("cyclone_client: NodeStatus from %s (vehicle %s, pid %llu): state '%s', health %s%s%s\n",
                    name.c_str(), str(s.header.vehicle_id), static_cast<unsigned long long>(s.pid), str(s.state),
                    health_name(s.health), *str(s.detail) ? ": " : "", str(s.detail));
      }
    });
    take_all<tandem_msg_Trajectory>(plan_reader, [&](const tandem_msg_Trajectory& t) {
      ++plans;
      const bool ours = t.goal_id == o.goal_id;
      if (ours) ++plans_for_goal;
      std::printf("cyclone_client: Trajectory plan %u for goal %u%s: %s, %u points, '%s', trigger '%s'\n", t.plan_id,
                  t.goal_id, ours ? " (ours)" : "",
                  t.kind == tandem_msg_TRAJECTORY_KIND_INITIAL ? "INITIAL" : "OPTIMISED", t.points._length,
                  str(t.solver_status), str(t.trigger));
      if (ours && t.points._length > 0) {
        const auto& last = t.points._buffer[t.points._length - 1];
        std::printf("cyclone_client:   ends at (%.2f, %.2f) m after %.1f s\n", last.x_m, last.y_m, last.t_s);
      }
    });

    // The goal, once usv_node is up and reads goals.
    if (!goal_sent && statuses.count("usv_node")) {
      dds_publication_matched_status_t m{};
      dds_get_publication_matched_status(goal_writer, &m);
      if (m.current_count > 0) {
        tandem_msg_MissionGoal g{};
        g.header.stamp_ns = unix_now_ns();
        g.header.frame_id = text("world");
        g.header.sequence_number = goals_sequence++;
        g.header.vehicle_id = text("usv1");
        g.goal_id = o.goal_id;
        g.source = text(kNodeName);
        g.x_m = o.goal_x_m;
        g.y_m = o.goal_y_m;
        g.psi_rad = 0.0;
        g.heading_free = true;
        g.position_tolerance_m = 1.5;
        g.heading_tolerance_rad = 0.5;
        g.cruise_speed_mps = 0.0;
        g.cancel = false;
        check(dds_write(goal_writer, &g), "dds_write MissionGoal");
        goal_sent = true;
        std::printf("cyclone_client: sent MissionGoal %u to usv1: (%.1f, %.1f) m, stamp %llu ns (%u goal readers)\n",
                    o.goal_id, o.goal_x_m, o.goal_y_m, static_cast<unsigned long long>(g.header.stamp_ns),
                    m.current_count);
      }
    }

    // The client's own heartbeat: each write asserts its liveliness.
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_status) {
      next_status = now + kStatusPeriod;
      const std::uint64_t stamp = unix_now_ns();
      tandem_msg_StatusValue values[2] = {{text("goals_sent"), goal_sent ? 1.0 : 0.0},
                                          {text("plans_received"), static_cast<double>(plans)}};
      tandem_msg_NodeStatus s{};
      s.header.stamp_ns = stamp;
      s.header.frame_id = text("none");
      s.header.sequence_number = status_sequence++;
      s.header.vehicle_id = text("fleet");
      s.node_name = text(kNodeName);
      s.state = text("running");
      s.health = tandem_msg_HEALTH_OK;
      s.detail = text("Cyclone DDS interoperability client");
      s.uptime_s = static_cast<double>(stamp - start_ns) * 1e-9;
      s.pid = static_cast<std::uint64_t>(::getpid());
      s.values._maximum = 2;
      s.values._length = 2;
      s.values._buffer = values;
      s.values._release = false;
      check(dds_write(status_writer, &s), "dds_write NodeStatus");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }

  const bool ok = done();
  // Every sample written reaches the readers matched now before the exit.
  dds_wait_for_acks(status_writer, DDS_SECS(2));
  dds_wait_for_acks(goal_writer, DDS_SECS(2));
  dds_liveliness_changed_status_t live{};
  dds_get_liveliness_changed_status(status_reader, &live);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::string seen;
  for (const auto& [name, n] : statuses) seen += (seen.empty() ? "" : ", ") + name + " " + std::to_string(n);
  std::printf("cyclone_client: received %llu VesselState, %llu Trajectory (%llu for goal %u), NodeStatus: %s\n",
              static_cast<unsigned long long>(states), static_cast<unsigned long long>(plans),
              static_cast<unsigned long long>(plans_for_goal), o.goal_id, seen.empty() ? "none" : seen.c_str());
  std::printf(
      "cyclone_client: tandem/status: %u writers alive, %u not alive (MANUAL_BY_TOPIC, lease 1 s); %u readers "
      "of its own status\n",
      live.alive_count, live.not_alive_count, status_readers());
  if (ok) {
    std::printf("cyclone_client: PASS after %.1f s\n", elapsed);
  } else {
    std::printf("cyclone_client: FAIL after %.1f s%s:%s%s%s%s%s\n", elapsed, g_stop ? " (stopped)" : " (timed out)",
                states ? "" : " no VesselState;", peers_seen() ? "" : " not every peer's NodeStatus;",
                goal_sent ? "" : " goal not sent (usv_node not seen or not reading goals);",
                plans_for_goal ? "" : " no Trajectory for the goal;",
                status_readers() >= expected.size() ? "" : " not every peer reads its status;");
  }
  std::fflush(stdout);
  dds_delete(participant);
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  Options options;
  if (!parse(argc, argv, options)) {
    usage();
    return 2;
  }
  if (!tandem::core::only_loopback_in_this_network_namespace()) {
    std::fprintf(stderr,
                 "cyclone_client: refusing to start: this network namespace has interfaces besides lo, and Cyclone "
                 "DDS 0.10 binds every address (run it under unshare -n)\n");
    return 2;
  }
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri == nullptr || *uri == '\0') {
    std::fprintf(stderr, "cyclone_client: CYCLONEDDS_URI is not set (tests/interop/cyclone_loopback.xml)\n");
    return 2;
  }
  ::signal(SIGTERM, on_signal);
  ::signal(SIGINT, on_signal);
  return run(options);
}
