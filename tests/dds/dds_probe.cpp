// dds_probe: the far end of the multi-process DDS tests. Each mode is one
// role (publish or receive a point set, a plan, a heartbeat) in a process of
// its own, exiting with a code the test checks:
//   0 success, 1 wrong content, 2 timeout (nothing arrived), 3 DDS error.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <thread>
#include <atomic>

#include "shared/core/clock.hpp"
#include "shared/core/shutdown.hpp"
#include "shared/dds/node_status.hpp"
#include "shared/dds/reader.hpp"
#include "shared/dds/writer.hpp"
#include "tests/dds/probe_messages.hpp"

namespace tandem::testing {
namespace {

using Steady = std::chrono::steady_clock;
constexpr int kOk = 0, kWrongContent = 1, kTimeout = 2, kDdsError = 3;

struct Options {
  std::string mode;
  int domain = 0;
  std::string profile = "loopback";
  int points = 20000;
  unsigned plan_id = 7;
  double wait_reader_s = 10.0;
  double period_s = 0.1;
  double for_s = 0.0;
  double timeout_s = 10.0;
  double lease_s = 1.0;
};

dds::DdsConfig config_of(const Options& o) {
  dds::DdsConfig c;
  c.domain_id = o.domain;
  c.profile = o.profile;
  c.qos.liveliness_lease_s = o.lease_s;
  return c;
}

std::chrono::duration<double> secs(double s) { return std::chrono::duration<double>(s); }

int publish_cloud(const Options& o) {
  dds::Participant participant("probe_cloud_writer", config_of(o));
  dds::Writer<msg::ObstacleCloud> writer(participant, dds::topics::kObstacles);
  if (o.wait_reader_s > 0 &&
      !writer.wait_for_readers(1, std::chrono::milliseconds(int(o.wait_reader_s * 1000)))) {
    std::printf("no reader matched within %.1f s\n", o.wait_reader_s);
    return kTimeout;
  }
  msg::ObstacleCloud cloud = make_cloud(o.points, 1);
  const auto start = Steady::now();
  do {
    writer.write(cloud);
    core::Shutdown::wait_for(std::chrono::duration_cast<std::chrono::nanoseconds>(secs(o.period_s)));
  } while (!core::Shutdown::requested() && Steady::now() - start < secs(o.for_s));
  writer.native()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
  std::printf("wrote %u clouds of %d points, %d readers matched\n", writer.written(), o.points,
              writer.matched());
  return kOk;
}

int receive_cloud(const Options& o) {
  dds::Participant participant("probe_cloud_reader", config_of(o));
  dds::Reader<msg::ObstacleCloud> reader(participant, dds::topics::kObstacles);
  msg::ObstacleCloud cloud;
  const auto until = Steady::now() + secs(o.timeout_s);
  while (Steady::now() < until && !core::Shutdown::requested()) {
    if (reader.wait_for_data(std::chrono::milliseconds(100)) && reader.take(cloud)) {
      const std::string problem = check_cloud(cloud, o.points, 1);
      std::printf("received a cloud of %zu points: %s\n", cloud.points_xyz_m().size() / 3,
                  problem.empty() ? "intact" : problem.c_str());
      return problem.empty() ? kOk : kWrongContent;
    }
  }
  std::printf("nothing received in %.1f s (%d writers matched)\n", o.timeout_s, reader.matched());
  return kTimeout;
}

int publish_plan(const Options& o) {
  dds::Participant participant("probe_plan_writer", config_of(o));
  dds::Writer<msg::Trajectory> writer(participant, dds::topics::kPlan);
  msg::Trajectory plan = make_plan(o.plan_id);
  writer.write(plan);
  std::printf("plan %u written\n", o.plan_id);
  std::fflush(stdout);
  while (!core::Shutdown::wait_for(std::chrono::milliseconds(100))) {
  }
  return kOk;
}

int receive_plan(const Options& o) {
  dds::Participant participant("probe_plan_reader", config_of(o));
  dds::Reader<msg::Trajectory> reader(participant, dds::topics::kPlan);
  msg::Trajectory plan;
  const auto until = Steady::now() + secs(o.timeout_s);
  while (Steady::now() < until && !core::Shutdown::requested()) {
    if (reader.wait_for_data(std::chrono::milliseconds(100)) && reader.take(plan)) {
      const std::string problem = check_plan(plan, o.plan_id);
      std::printf("received plan %u: %s\n", plan.plan_id(),
                  problem.empty() ? "intact" : problem.c_str());
      return problem.empty() ? kOk : kWrongContent;
    }
  }
  std::printf("no plan received in %.1f s\n", o.timeout_s);
  return kTimeout;
}

// A late joiner of usv_node's plan topic: succeeds once it holds an initial
// and an optimised trajectory of the same plan, both non-empty, the optimised
// one with a usable solver status.
int receive_plan_pair(const Options& o) {
  dds::Participant participant("probe_plan_pair_reader", config_of(o));
  dds::Reader<msg::Trajectory> reader(participant, dds::topics::kPlan);
  std::map<std::uint32_t, std::pair<bool, bool>> seen;  // plan_id -> (initial, optimised)
  msg::Trajectory plan;
  const auto until = Steady::now() + secs(o.timeout_s);
  while (Steady::now() < until && !core::Shutdown::requested()) {
    if (!reader.wait_for_data(std::chrono::milliseconds(100))) continue;
    while (reader.take(plan)) {
      if (plan.points().empty()) continue;
      auto& s = seen[plan.plan_id()];
      if (plan.kind() == msg::TRAJECTORY_KIND_INITIAL) s.first = true;
      const std::string& status = plan.solver_status();
      if (plan.kind() == msg::TRAJECTORY_KIND_OPTIMISED &&
          (status.rfind("success", 0) == 0 || status.rfind("stopped_early", 0) == 0)) {
        s.second = true;
      }
      if (s.first && s.second) {
        std::printf("plan %u: initial and optimised (%zu points; %s)\n", plan.plan_id(), plan.points().size(),
                    status.c_str());
        return kOk;
      }
    }
  }
  std::printf("no initial + optimised pair received in %.1f s\n", o.timeout_s);
  return kTimeout;
}

// Listens to everything sim_node publishes; succeeds once each topic has
// delivered a well-formed sample.
int sim_topics(const Options& o) {
  dds::Participant participant("probe_sim_listener", config_of(o));
  std::atomic<int> states{0}, true_states{0}, uav{0}, frames{0}, scans{0}, clocks{0}, goals{0};
  std::atomic<int> bad_frames{0};
  auto count = [](std::atomic<int>& n) { return [&n](const auto&, const auto&) { ++n; }; };
  dds::Reader<msg::VesselState> r1(participant, dds::topics::kVesselState, count(states));
  dds::Reader<msg::VesselState> r2(participant, dds::topics::kVesselStateTrue, count(true_states));
  dds::Reader<msg::UavState> r3(participant, dds::topics::kUavState, count(uav));
  dds::Reader<msg::CameraFrame> r4(
      participant, dds::topics::kCamera, [&](const msg::CameraFrame& f, const auto&) {
        const std::size_t pixels = std::size_t(f.intrinsics().width_px()) * f.intrinsics().height_px();
        const bool ok = f.encoding() == "rgb8" && f.image().size() == 3 * pixels &&
                        f.depth_m().size() == pixels && f.T_world_camera()[15] == 1.0;
        ok ? ++frames : ++bad_frames;
      });
  dds::Reader<msg::RangeScan> r5(participant, dds::topics::kRangeScan, count(scans));
  dds::Reader<msg::Clock> r6(participant, dds::topics::kClock, count(clocks));
  dds::Reader<msg::MissionGoal> r7(participant, dds::topics::kGoal, count(goals));
  std::atomic<int> clouds{0};
  dds::Reader<msg::ObstacleCloud> r8(participant, dds::topics::kObstacles, count(clouds));
  const auto until = Steady::now() + secs(o.timeout_s);
  auto all = [&] {
    return states > 0 && true_states > 0 && uav > 0 && frames > 0 && scans > 0 && clocks > 0 &&
           goals > 0 && clouds > 0;
  };
  while (!all() && Steady::now() < until && !core::Shutdown::requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("state %d, true state %d, uav %d, camera %d (bad %d), scan %d, clock %d, goal %d, "
              "obstacle clouds %d\n",
              states.load(), true_states.load(), uav.load(), frames.load(), bad_frames.load(),
              scans.load(), clocks.load(), goals.load(), clouds.load());
  if (bad_frames > 0) return kWrongContent;
  return all() ? kOk : kTimeout;
}

int heartbeat(const Options& o) {
  const core::SystemClock clock;
  dds::Participant participant("probe_heartbeat", config_of(o));
  dds::Heartbeat beat(participant, "probe_heartbeat", "test", clock);
  beat.set_state("running");
  std::printf("heartbeat running, lease %.2f s\n", o.lease_s);
  std::fflush(stdout);
  do {
    beat.publish();
  } while (!core::Shutdown::wait_for(std::chrono::milliseconds(int(o.lease_s * 250))));
  return kOk;
}

}  // namespace
}  // namespace tandem::testing

int main(int argc, char** argv) {
  using namespace tandem::testing;
  Options o;
  CLI::App app{"dds_probe: one end of a multi-process DDS test"};
  app.add_option("mode", o.mode, "publish-cloud, receive-cloud, publish-plan, receive-plan, receive-plan-pair, heartbeat, sim-topics")
      ->required();
  app.add_option("--domain", o.domain)->required();
  app.add_option("--profile", o.profile);
  app.add_option("--points", o.points);
  app.add_option("--plan-id", o.plan_id);
  app.add_option("--wait-reader-s", o.wait_reader_s);
  app.add_option("--period-s", o.period_s);
  app.add_option("--for-s", o.for_s);
  app.add_option("--timeout-s", o.timeout_s);
  app.add_option("--lease-s", o.lease_s);
  CLI11_PARSE(app, argc, argv);
  tandem::core::Shutdown::install();
  try {
    if (o.mode == "publish-cloud") return publish_cloud(o);
    if (o.mode == "receive-cloud") return receive_cloud(o);
    if (o.mode == "publish-plan") return publish_plan(o);
    if (o.mode == "receive-plan") return receive_plan(o);
    if (o.mode == "receive-plan-pair") return receive_plan_pair(o);
    if (o.mode == "heartbeat") return heartbeat(o);
    if (o.mode == "sim-topics") return sim_topics(o);
  } catch (const std::exception& e) {
    std::printf("error: %s\n", e.what());
    return kDdsError;
  }
  std::printf("unknown mode %s\n", o.mode.c_str());
  return kDdsError;
}
