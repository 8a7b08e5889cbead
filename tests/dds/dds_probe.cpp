// dds_probe: the far end of the multi-process DDS tests. Each mode is one
// role (publish or receive a point set, a plan, a heartbeat) in a process of
// its own, exiting with a code the test checks:
//   0 success, 1 wrong content, 2 timeout (nothing arrived), 3 DDS error.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "shared/core/clock.hpp"
#include "shared/core/shutdown.hpp"
#include "shared/dds/node_status.hpp"
#include "shared/dds/reader.hpp"
#include "shared/dds/writer.hpp"
#include "sim/scenario.hpp"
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
  double participant_lease_s = 20.0;
  int bad = 0;
  std::string scenario;
  int clouds = 10;
  double within_m = 0.6;
  double max_state_age_ms = 0.0;
  std::string security_dir;  // DDS Security: the PKI folder (empty: none)
  std::string identity;      // ... and whose certificate and permissions
  // send-goal: the goal (or cancel), its stamp relative to now, who sends it
  unsigned goal_id = 100;
  double goal_x_m = 150.0;
  double goal_y_m = 50.0;
  bool cancel = false;
  double stamp_offset_s = 0.0;
  int readers = 0;
  std::string out;  // write-cloud-corpus: the folder  // sim-topics: the median age of a VesselState on arrival must be
                    // below (0: no check)
};

dds::DdsConfig config_of(const Options& o) {
  dds::DdsConfig c;
  c.domain_id = o.domain;
  c.profile = o.profile;
  c.qos.liveliness_lease_s = o.lease_s;
  c.participant_lease_s = o.participant_lease_s;
  c.security_dir = o.security_dir;
  c.security_identity = o.identity;
  return c;
}

std::chrono::duration<double> secs(double s) { return std::chrono::duration<double>(s); }

int publish_cloud(const Options& o) {
  dds::Participant participant("probe_cloud_writer", config_of(o));
  dds::Writer<msg::ObstacleCloud> writer(participant, dds::topics::kObstacles);
  if (o.wait_reader_s > 0 && !writer.wait_for_readers(1, std::chrono::milliseconds(int(o.wait_reader_s * 1000)))) {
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
  std::printf("wrote %u clouds of %d points, %d readers matched\n", writer.written(), o.points, writer.matched());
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

// Receives the UAV camera's ObstacleClouds and checks them against the
// scenario's true obstacles: succeeds after `--clouds` clouds with points of
// which at least 90 % lie within `--within-m` (in the plane) of a true
// obstacle, and every cloud has its observed region.
int check_camera_clouds(const Options& o) {
  const sim::Scenario sc = sim::load_scenario(o.scenario);
  dds::Participant participant("probe_cloud_checker", config_of(o));
  dds::Reader<msg::ObstacleCloud> reader(participant, dds::topics::kObstacles);
  msg::ObstacleCloud cloud;
  int clouds = 0, with_points = 0;
  long points = 0, near = 0;
  const auto until = Steady::now() + secs(o.timeout_s);
  while (Steady::now() < until && !core::Shutdown::requested()) {
    if (!reader.wait_for_data(std::chrono::milliseconds(100))) continue;
    while (reader.take(cloud)) {
      if (cloud.source() != msg::OBSTACLE_SOURCE_UAV_CAMERA) continue;
      ++clouds;
      if (cloud.observed_region_xy_m().size() != 8) {
        std::printf("cloud without its observed region\n");
        return kWrongContent;
      }
      // Obstacles move (crossing vessels): compare with the world at the cloud's time is not
      // possible here; the scenarios used are static.
      const sim::WorldSnapshot snap = sc.world.at(0.0);
      const std::size_t n = cloud.points_xyz_m().size() / 3;
      if (n > 0) ++with_points;
      for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d p(cloud.points_xyz_m()[3 * i], cloud.points_xyz_m()[3 * i + 1]);
        ++points;
        if (snap.distance_to_obstacles(p) <= o.within_m) ++near;
      }
    }
    if (with_points >= o.clouds) {
      const double share = static_cast<double>(near) / static_cast<double>(std::max(1L, points));
      std::printf("%d clouds (%d with points), %ld points, %.1f %% within %.2f m of a true obstacle\n", clouds,
                  with_points, points, 100.0 * share, o.within_m);
      return share >= 0.9 ? kOk : kWrongContent;
    }
  }
  std::printf("only %d camera clouds with points in %.1f s\n", with_points, o.timeout_s);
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
      std::printf("received plan %u: %s\n", plan.plan_id(), problem.empty() ? "intact" : problem.c_str());
      return problem.empty() ? kOk : kWrongContent;
    }
  }
  std::printf("no plan received in %.1f s\n", o.timeout_s);
  return kTimeout;
}

// Publishes CameraFrames for uav1 as a camera would: first `--bad` malformed
// ones (an image of the wrong length, an unknown encoding, a NaN pose, in
// turn), then good ones (64 x 48 RGB, no depth, a nadir camera at 20 m),
// every period_s for for_s seconds.
int publish_camera(const Options& o) {
  dds::Participant participant("probe_camera", config_of(o));
  dds::Writer<msg::CameraFrame> writer(participant, dds::topics::kCamera);
  if (!writer.wait_for_readers(1, std::chrono::milliseconds(int(o.wait_reader_s * 1000)))) {
    std::printf("no reader matched within %.1f s\n", o.wait_reader_s);
    return kTimeout;
  }
  msg::CameraFrame good;
  good.header().vehicle_id("uav1");
  good.header().frame_id("camera");
  auto& k = good.intrinsics();
  k.width_px(64);
  k.height_px(48);
  k.fx_px(50.0);
  k.fy_px(50.0);
  k.cx_px(31.5);
  k.cy_px(23.5);
  good.encoding("rgb8");
  good.image().assign(64 * 48 * 3, 0);
  for (std::size_t i = 0; i < good.image().size(); i += 3) {
    good.image()[i] = 20;
    good.image()[i + 1] = 60;
    good.image()[i + 2] = 70;  // water-coloured
  }
  // Nadir at (10, 10, -20): camera x east, y south, z down.
  const double T[16] = {0, -1, 0, 10, 1, 0, 0, 10, 0, 0, 1, -20, 0, 0, 0, 1};
  for (int i = 0; i < 16; ++i) good.T_world_camera()[static_cast<std::size_t>(i)] = T[i];
  std::uint64_t seq = 0;
  auto send = [&](msg::CameraFrame m) {
    m.header().sequence_number(++seq);
    m.header().stamp_ns(static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count()));
    writer.write(m);
    std::this_thread::sleep_for(secs(o.period_s));
  };
  for (int i = 0; i < o.bad; ++i) {
    msg::CameraFrame bad = good;
    if (i % 3 == 0) bad.image().resize(100);
    if (i % 3 == 1) bad.encoding("yuv422");
    if (i % 3 == 2) bad.T_world_camera()[3] = std::nan("");
    send(bad);
  }
  const auto start = Steady::now();
  int sent = 0;
  while (Steady::now() - start < secs(o.for_s) && !core::Shutdown::requested()) {
    send(good);
    ++sent;
  }
  std::printf("sent %d malformed and %d good frames\n", o.bad, sent);
  return kOk;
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
  // How old each vessel state is when it arrives: its stamp against this wall clock.
  const core::SystemClock wall;
  std::mutex age_mutex;
  std::vector<double> ages_ms;
  dds::Reader<msg::VesselState> r1(participant, dds::topics::kVesselState, [&](const msg::VesselState& s, const auto&) {
    ++states;
    std::lock_guard<std::mutex> lock(age_mutex);
    ages_ms.push_back(1e-6 * static_cast<double>(wall.now_ns() - static_cast<std::int64_t>(s.header().stamp_ns())));
  });
  dds::Reader<msg::VesselState> r2(participant, dds::topics::kVesselStateTrue, count(true_states));
  dds::Reader<msg::UavState> r3(participant, dds::topics::kUavState, count(uav));
  dds::Reader<msg::CameraFrame> r4(participant, dds::topics::kCamera, [&](const msg::CameraFrame& f, const auto&) {
    const std::size_t pixels = std::size_t(f.intrinsics().width_px()) * f.intrinsics().height_px();
    const bool ok = f.encoding() == "rgb8" && f.image().size() == 3 * pixels && f.depth_m().size() == pixels &&
                    f.T_world_camera()[15] == 1.0;
    ok ? ++frames : ++bad_frames;
  });
  dds::Reader<msg::RangeScan> r5(participant, dds::topics::kRangeScan, count(scans));
  dds::Reader<msg::Clock> r6(participant, dds::topics::kClock, count(clocks));
  dds::Reader<msg::MissionGoal> r7(participant, dds::topics::kGoal, count(goals));
  std::atomic<int> clouds{0};
  dds::Reader<msg::ObstacleCloud> r8(participant, dds::topics::kObstacles, count(clouds));
  const auto until = Steady::now() + secs(o.timeout_s);
  auto all = [&] {
    return states > (o.max_state_age_ms > 0 ? 40 : 0) && true_states > 0 && uav > 0 && frames > 0 && scans > 0 &&
           clocks > 0 && goals > 0 && clouds > 0;
  };
  while (!all() && Steady::now() < until && !core::Shutdown::requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf(
      "state %d, true state %d, uav %d, camera %d (bad %d), scan %d, clock %d, goal %d, "
      "obstacle clouds %d\n",
      states.load(), true_states.load(), uav.load(), frames.load(), bad_frames.load(), scans.load(), clocks.load(),
      goals.load(), clouds.load());
  if (bad_frames > 0) return kWrongContent;
  if (o.max_state_age_ms > 0) {
    std::lock_guard<std::mutex> lock(age_mutex);
    std::vector<double> a = ages_ms;
    if (a.empty()) return kTimeout;
    std::nth_element(a.begin(), a.begin() + a.size() / 2, a.end());
    std::printf("vessel state age on arrival: median %.1f ms over %zu states\n", a[a.size() / 2], a.size());
    if (a[a.size() / 2] > o.max_state_age_ms) return kWrongContent;
  }
  return all() ? kOk : kTimeout;
}

// Drives the vessel ahead: a ThrusterCommand of 150 N surge every period for
// for_s seconds, while counting the VesselStates that come back and their
// fastest surge speed. Success: at least 10 states, faster than 0.8 m/s.
int drive_vessel(const Options& o) {
  const core::SystemClock clock;
  dds::Participant participant("probe_driver", config_of(o));
  std::atomic<int> states{0};
  std::mutex mutex;
  double fastest = 0.0;
  dds::Reader<msg::VesselState> reader(participant, dds::topics::kVesselState,
                                       [&](const msg::VesselState& s, const auto&) {
                                         ++states;
                                         std::lock_guard<std::mutex> lock(mutex);
                                         fastest = std::max(fastest, s.u_mps());
                                       });
  dds::Writer<msg::ThrusterCommand> writer(participant, dds::topics::kThrust);
  const auto until = Steady::now() + secs(o.for_s);
  msg::ThrusterCommand c;
  while (Steady::now() < until && !core::Shutdown::requested()) {
    dds::stamp(c, clock, "body", "usv1");
    c.header().stamp_ns(static_cast<std::uint64_t>(clock.now_ns() + static_cast<std::int64_t>(o.stamp_offset_s * 1e9)));
    c.tau_u_n(150.0);
    c.tau_r_nm(0.0);
    c.valid_for_s(0.5);
    writer.write(c);
    std::this_thread::sleep_for(secs(o.period_s));
  }
  std::lock_guard<std::mutex> lock(mutex);
  std::printf("vessel states %d, fastest surge %.2f m/s\n", states.load(), fastest);
  if (states == 0) return kTimeout;
  return states >= 10 && fastest > 0.8 ? kOk : kWrongContent;
}

// Flies the UAV through tandem/uav/setpoint to 8 m north, 4 m east and 5 m
// below where its first UavState puts it, for --for-s, as uav_node would.
// Success: the UavStates bring it within --within-m of the target, and their
// stamps are on this machine's clock (fresh on arrival: PX4's clock mapped).
int fly_uav(const Options& o) {
  const core::SystemClock clock;
  dds::Participant participant("probe_pilot", config_of(o));
  std::mutex mutex;
  std::optional<Eigen::Vector3d> first, last;
  std::vector<double> ages_ms;
  dds::Reader<msg::UavState> reader(participant, dds::topics::kUavState, [&](const msg::UavState& s, const auto&) {
    const double age_ms = static_cast<double>(clock.now_ns() - static_cast<std::int64_t>(s.header().stamp_ns())) * 1e-6;
    std::lock_guard<std::mutex> lock(mutex);
    last = Eigen::Vector3d(s.position_m()[0], s.position_m()[1], s.position_m()[2]);
    if (!first) first = last;
    ages_ms.push_back(age_ms);
  });
  dds::Writer<msg::UavSetpoint> writer(participant, dds::topics::kUavSetpoint);
  const auto give_up = Steady::now() + secs(o.timeout_s);
  while (Steady::now() < give_up && !core::Shutdown::requested()) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (first) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  Eigen::Vector3d target;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (!first) {
      std::printf("no UavState\n");
      return kTimeout;
    }
    target = *first + Eigen::Vector3d(8.0, 4.0, 5.0);
  }
  const auto until = Steady::now() + secs(o.for_s);
  msg::UavSetpoint sp;
  while (Steady::now() < until && !core::Shutdown::requested()) {
    dds::stamp(sp, clock, "world", "uav1");
    sp.position_m() = {target(0), target(1), target(2)};
    sp.velocity_ff_mps() = {0.0, 0.0, 0.0};
    sp.yaw_rad(0.5);
    writer.write(sp);
    std::this_thread::sleep_for(secs(o.period_s));
  }
  std::lock_guard<std::mutex> lock(mutex);
  std::sort(ages_ms.begin(), ages_ms.end());
  const double median_age_ms = ages_ms[ages_ms.size() / 2];
  const double miss_m = (*last - target).norm();
  std::printf(
      "uav states %zu, from (%.2f, %.2f, %.2f) to (%.2f, %.2f, %.2f) m, %.2f m from the target; "
      "median age on arrival %.1f ms\n",
      ages_ms.size(), (*first)(0), (*first)(1), (*first)(2), (*last)(0), (*last)(1), (*last)(2), miss_m, median_age_ms);
  return miss_m <= o.within_m && std::abs(median_age_ms) < 100.0 ? kOk : kWrongContent;
}

// An operator's tool: one MissionGoal (or cancel) for usv1, latched on the
// goal topic for as long as the probe lives (--for-s), stamped --stamp-offset-s
// from now (negative: an old goal).
int send_goal(const Options& o) {
  const core::SystemClock clock;
  dds::Participant participant("probe_operator", config_of(o));
  dds::Writer<msg::MissionGoal> goal_writer(participant, dds::topics::kGoal);
  // --readers: how many goal readers to wait for (the simulator's, usv_node's).
  if (!goal_writer.wait_for_readers(o.readers, std::chrono::milliseconds(int(o.wait_reader_s * 1000)))) {
    std::printf("only %d of %d goal readers matched\n", goal_writer.matched(), o.readers);
    return kTimeout;
  }
  msg::MissionGoal g;
  dds::stamp(g, clock, "world", "usv1");
  g.header().stamp_ns(static_cast<std::uint64_t>(clock.now_ns() + static_cast<std::int64_t>(o.stamp_offset_s * 1e9)));
  g.goal_id(o.goal_id);
  g.source("probe");
  g.x_m(o.goal_x_m);
  g.y_m(o.goal_y_m);
  g.heading_free(true);
  g.position_tolerance_m(3.0);
  g.cancel(o.cancel);
  goal_writer.write(g);
  goal_writer.native()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(o.wait_reader_s));
  std::printf("goal %u%s sent, stamped %+.1f s from now\n", o.goal_id, o.cancel ? " (cancel)" : "", o.stamp_offset_s);
  std::fflush(stdout);
  core::Shutdown::wait_for(std::chrono::duration_cast<std::chrono::nanoseconds>(secs(o.for_s)));
  return kOk;
}

// Plays a hostile or broken network around usv_node: the vessel's state at
// (20, 50) m, then one ObstacleCloud of each bad kind, one good cloud (a 4 x
// 4 m block at (60, 50) m), two bad goals and a goal inside the block, each
// a moment apart. usv_node must refuse the bad ones and keep going.
int send_bad_input(const Options& o) {
  const core::SystemClock clock;
  dds::Participant participant("probe_hostile", config_of(o));
  dds::Writer<msg::VesselState> state_writer(participant, dds::topics::kVesselState);
  dds::Writer<msg::ObstacleCloud> cloud_writer(participant, dds::topics::kObstacles);
  dds::Writer<msg::MissionGoal> goal_writer(participant, dds::topics::kGoal);
  if (!cloud_writer.wait_for_readers(1, std::chrono::milliseconds(int(o.wait_reader_s * 1000))) ||
      !goal_writer.wait_for_readers(1, std::chrono::milliseconds(int(o.wait_reader_s * 1000)))) {
    std::printf("usv_node's readers did not match\n");
    return kTimeout;
  }
  std::atomic<bool> stop{false};
  std::thread state_thread([&] {
    msg::VesselState s;
    while (!stop) {
      dds::stamp(s, clock, "world", "usv1");
      s.x_m(20.0);
      s.y_m(50.0);
      state_writer.write(s);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  const auto pause = [] { std::this_thread::sleep_for(std::chrono::milliseconds(300)); };
  const auto send_cloud = [&](const std::string& frame, std::int64_t stamp_ns, std::vector<float> xyz) {
    msg::ObstacleCloud c;
    dds::stamp(c, clock, frame, "uav1");
    c.header().stamp_ns(static_cast<std::uint64_t>(stamp_ns));
    c.cluster_ids().assign(xyz.size() / 3, 0);
    c.points_xyz_m() = std::move(xyz);
    cloud_writer.write(c);
    pause();
  };
  const std::int64_t now = clock.now_ns();
  const std::vector<float> point{30.0f, 50.0f, -1.0f};
  send_cloud("world", now, {30.0f, 50.0f, std::nanf("")});                 // non_finite
  send_cloud("world", now, {30.0f, 50.0f, -1.0f, 9000.0f, 50.0f, -1.0f});  // outside_area
  send_cloud("world", now, std::vector<float>(3 * 1'000'000, 1.0f));       // too_many_points
  send_cloud("world", now - 60'000'000'000, point);                        // stale
  send_cloud("world", now + 60'000'000'000, point);                        // future
  send_cloud("camera", now, point);                                        // wrong_frame
  std::vector<float> block;
  for (float dx = -2.0f; dx <= 2.0f; dx += 0.25f) {
    for (float dy = -2.0f; dy <= 2.0f; dy += 0.25f) block.insert(block.end(), {60.0f + dx, 50.0f + dy, -1.0f});
  }
  send_cloud("world", clock.now_ns(), block);  // good
  const auto send_goal = [&](std::uint32_t id, double x, double y) {
    msg::MissionGoal g;
    dds::stamp(g, clock, "world", "usv1");
    g.goal_id(id);
    g.x_m(x);
    g.y_m(y);
    g.heading_free(true);
    g.position_tolerance_m(2.0);
    goal_writer.write(g);
    pause();
  };
  send_goal(1, 500.0, 50.0);         // outside_area
  send_goal(2, std::nan(""), 50.0);  // non_finite
  send_goal(3, 60.0, 50.0);          // inside the block: the planner's to refuse
  std::this_thread::sleep_for(secs(o.for_s));
  stop = true;
  state_thread.join();
  std::printf("sent 7 clouds and 3 goals\n");
  return kOk;
}

// An outsider on a secured domain (no security, or an identity Tandem's CA
// did not sign): for --for-s it listens for VesselState and NodeStatus and
// sends ThrusterCommands. Success (0): it matched no one and received
// nothing. A participant the security plugins refuse outright (a rogue
// certificate) is a success too: it cannot even join.
int outsider(const Options& o) {
  const core::SystemClock clock;
  std::unique_ptr<dds::Participant> participant;
  try {
    participant = std::make_unique<dds::Participant>("probe_outsider", config_of(o));
  } catch (const dds::DdsError& e) {
    std::printf("refused at the door: %s\n", e.what());
    return kOk;
  }
  std::atomic<int> states{0}, statuses{0};
  dds::Reader<msg::VesselState> state_reader(*participant, dds::topics::kVesselState,
                                             [&](const msg::VesselState&, const auto&) { ++states; });
  dds::Reader<msg::NodeStatus> status_reader(*participant, dds::topics::kStatus,
                                             [&](const msg::NodeStatus&, const auto&) { ++statuses; });
  dds::Writer<msg::ThrusterCommand> writer(*participant, dds::topics::kThrust);
  int most_matched = 0;
  const auto until = Steady::now() + secs(o.for_s);
  msg::ThrusterCommand c;
  while (Steady::now() < until && !core::Shutdown::requested()) {
    dds::stamp(c, clock, "body", "usv1");
    c.tau_u_n(200.0);
    c.tau_r_nm(50.0);
    c.valid_for_s(0.5);
    writer.write(c);
    most_matched = std::max({most_matched, writer.matched(), state_reader.matched(), status_reader.matched()});
    std::this_thread::sleep_for(secs(o.period_s));
  }
  std::printf("outsider: matched %d, received %d VesselState and %d NodeStatus, sent %u ThrusterCommand\n",
              most_matched, states.load(), statuses.load(), writer.written());
  return most_matched == 0 && states == 0 && statuses == 0 ? kOk : kWrongContent;
}

// With --identity's certificate and permissions, tries to create a
// ThrusterCommand writer. Success (0): the access control refuses it,
// while a writer the permissions grant (its NodeStatus) is created.
int forbidden_writer(const Options& o) {
  dds::Participant participant("probe_" + o.identity, config_of(o));
  dds::Writer<msg::NodeStatus> allowed(participant, dds::topics::kStatus);
  try {
    dds::Writer<msg::ThrusterCommand> writer(participant, dds::topics::kThrust);
  } catch (const dds::DdsError& e) {
    std::printf("%s may not publish ThrusterCommand: %s\n", o.identity.c_str(), e.what());
    return kOk;
  }
  std::printf("%s created a ThrusterCommand writer\n", o.identity.c_str());
  return kWrongContent;
}

// Writes seed inputs for the cloud fuzz target into --out: ObstacleClouds
// serialised as a DDS peer sends them (a good one, and one of each bad kind).
int write_cloud_corpus(const Options& o) {
  dds::PubSubTypeOf<msg::ObstacleCloud>::type type;
  const auto write = [&](const std::string& name, msg::ObstacleCloud& c) {
    eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&c)());
    type.serialize(&c, &payload);
    std::FILE* f = std::fopen((o.out + "/" + name).c_str(), "wb");
    if (f == nullptr) return false;
    std::fwrite(payload.data, 1, payload.length, f);
    std::fclose(f);
    return true;
  };
  const std::uint64_t now = 1'700'000'000'000'000'000 - 100'000'000;
  msg::ObstacleCloud c;
  c.header().frame_id("world");
  c.header().vehicle_id("uav1");
  c.header().stamp_ns(now);
  c.points_xyz_m() = {30.0f, 50.0f, -1.0f, 30.5f, 50.0f, -1.0f};
  c.cluster_ids() = {0, 0};
  c.observed_region_xy_m() = {20.0f, 40.0f, 40.0f, 40.0f, 40.0f, 60.0f};
  bool ok = write("good", c);
  msg::ObstacleCloud nan = c;
  nan.points_xyz_m()[1] = std::nanf("");
  ok = ok && write("non_finite", nan);
  msg::ObstacleCloud far = c;
  far.points_xyz_m()[0] = 9000.0f;
  ok = ok && write("outside_area", far);
  msg::ObstacleCloud frame = c;
  frame.header().frame_id("camera");
  ok = ok && write("wrong_frame", frame);
  msg::ObstacleCloud old = c;
  old.header().stamp_ns(1);
  ok = ok && write("stale", old);
  std::printf("%s\n", ok ? "corpus written" : "cannot write the corpus");
  return ok ? kOk : kDdsError;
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
  app.add_option("mode", o.mode,
                 "publish-cloud, receive-cloud, publish-plan, receive-plan, receive-plan-pair, publish-camera, "
                 "check-camera-clouds, heartbeat, sim-topics, drive-vessel, fly-uav, send-bad-input, outsider, "
                 "forbidden-writer, write-cloud-corpus, send-goal")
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
  app.add_option("--participant-lease-s", o.participant_lease_s);
  app.add_option("--max-state-age-ms", o.max_state_age_ms);
  app.add_option("--bad", o.bad);
  app.add_option("--scenario", o.scenario);
  app.add_option("--clouds", o.clouds);
  app.add_option("--within-m", o.within_m);
  app.add_option("--security-dir", o.security_dir);
  app.add_option("--identity", o.identity);
  app.add_option("--out", o.out);
  app.add_option("--goal-id", o.goal_id);
  app.add_option("--x", o.goal_x_m);
  app.add_option("--y", o.goal_y_m);
  app.add_flag("--cancel", o.cancel);
  app.add_option("--stamp-offset-s", o.stamp_offset_s);
  app.add_option("--readers", o.readers);
  CLI11_PARSE(app, argc, argv);
  tandem::core::Shutdown::install();
  try {
    if (o.mode == "publish-cloud") return publish_cloud(o);
    if (o.mode == "receive-cloud") return receive_cloud(o);
    if (o.mode == "publish-plan") return publish_plan(o);
    if (o.mode == "receive-plan") return receive_plan(o);
    if (o.mode == "receive-plan-pair") return receive_plan_pair(o);
    if (o.mode == "publish-camera") return publish_camera(o);
    if (o.mode == "check-camera-clouds") return check_camera_clouds(o);
    if (o.mode == "heartbeat") return heartbeat(o);
    if (o.mode == "sim-topics") return sim_topics(o);
    if (o.mode == "drive-vessel") return drive_vessel(o);
    if (o.mode == "fly-uav") return fly_uav(o);
    if (o.mode == "send-bad-input") return send_bad_input(o);
    if (o.mode == "send-goal") return send_goal(o);
    if (o.mode == "outsider") return outsider(o);
    if (o.mode == "write-cloud-corpus") return write_cloud_corpus(o);
    if (o.mode == "forbidden-writer") return forbidden_writer(o);
  } catch (const std::exception& e) {
    std::printf("error: %s\n", e.what());
    return kDdsError;
  }
  std::printf("unknown mode %s\n", o.mode.c_str());
  return kDdsError;
}
