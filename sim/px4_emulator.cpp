#include "sim/px4_emulator.hpp"

#include <cmath>
#include <limits>

namespace tandem::sim {

namespace {

constexpr std::uint8_t kNavStateLoiter = 4;
constexpr std::uint8_t kNavStateOffboard = 14;
constexpr std::uint32_t kCommandSetMode = 176;
constexpr std::uint32_t kCommandArmDisarm = 400;
constexpr float kCustomMainModeOffboard = 6.0f;

UavSetpointCommand hold_at(const Eigen::Vector3d& position, double yaw_rad) {
  UavSetpointCommand c;
  c.position_ned_m = position;
  c.yaw_rad = yaw_rad;
  return c;
}

}  // namespace

bool Px4ModeLogic::heartbeat_fresh(double t_s) const {
  return last_heartbeat_s_ && t_s - *last_heartbeat_s_ <= config_.offboard_loss_timeout_s;
}

void Px4ModeLogic::set_nav_state(std::uint8_t state, double t_s) {
  if (state == nav_state_) return;
  nav_state_ = state;
  nav_state_since_s_ = t_s;
}

void Px4ModeLogic::on_heartbeat(double t_s, const dds::px4::OffboardControlMode_& heartbeat) {
  last_heartbeat_s_ = t_s;
  heartbeat_position_ = heartbeat.position();
}

void Px4ModeLogic::on_setpoint(double, const dds::px4::TrajectorySetpoint_& setpoint) { setpoint_ = setpoint; }

bool Px4ModeLogic::on_command(double t_s, const dds::px4::VehicleCommand_& command) {
  bool accepted = false;
  if (command.command() == kCommandSetMode && command.param1() == 1.0f && command.param2() == kCustomMainModeOffboard) {
    // PX4 refuses offboard without the heartbeat (and something to fly).
    accepted = heartbeat_fresh(t_s) && heartbeat_position_ && setpoint_.has_value();
    if (accepted) {
      user_intention_ = kNavStateOffboard;
      set_nav_state(kNavStateOffboard, t_s);
      hold_.reset();
    }
  } else if (command.command() == kCommandArmDisarm) {
    accepted = command.param1() == 1.0f;  // arming a hovering vehicle: it is armed; disarming in flight: refused
    if (accepted) armed_ = true;
  }
  if (!accepted) ++commands_denied_;
  return accepted;
}

UavSetpointCommand Px4ModeLogic::step(double t_s, const Eigen::Vector3d& position_world, double yaw_rad) {
  if (nav_state_ == kNavStateOffboard && !heartbeat_fresh(t_s)) {
    // Offboard lost: PX4's failsafe holds where the vehicle is.
    ++offboard_losses_;
    set_nav_state(kNavStateLoiter, t_s);
    hold_.reset();
  }
  if (nav_state_ == kNavStateOffboard && setpoint_) {
    const auto& p = setpoint_->position();
    if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) {
      UavSetpointCommand c;
      c.position_ned_m = config_.local_origin_in_world_m + Eigen::Vector3d(p[0], p[1], p[2]);
      const auto& v = setpoint_->velocity();
      if (std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2])) {
        c.velocity_ff_ned_mps = Eigen::Vector3d(v[0], v[1], v[2]);
      }
      c.yaw_rad = std::isfinite(setpoint_->yaw()) ? setpoint_->yaw() : yaw_rad;
      return c;
    }
  }
  // Position mode, the failsafe hold, or an offboard setpoint without a position.
  if (!hold_) hold_ = hold_at(position_world, yaw_rad);
  return *hold_;
}

Px4Emulator::Px4Emulator(dds::Participant& participant, const Px4EmulatorConfig& config)
    : config_(config),
      topics_(config.px4_namespace),
      logic_(config),
      odometry_writer_(participant, topics_.odometry()),
      status_writer_(participant, topics_.status()) {
  // PX4's own subscriptions are best-effort (the QoS of the fmu/out readers).
  const auto best_effort = [](auto topic) {
    topic.qos = dds::QosClass::kPx4Out;
    return topic;
  };
  heartbeat_reader_ = std::make_unique<dds::Reader<dds::px4::OffboardControlMode_>>(
      participant, best_effort(topics_.offboard_control_mode()),
      [this](const dds::px4::OffboardControlMode_& m, const auto&) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++stats_.heartbeats_rx;
        logic_.on_heartbeat(now_s_, m);
      });
  setpoint_reader_ = std::make_unique<dds::Reader<dds::px4::TrajectorySetpoint_>>(
      participant, best_effort(topics_.trajectory_setpoint()),
      [this](const dds::px4::TrajectorySetpoint_& m, const auto&) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++stats_.setpoints_rx;
        logic_.on_setpoint(now_s_, m);
      });
  command_reader_ = std::make_unique<dds::Reader<dds::px4::VehicleCommand_>>(
      participant, best_effort(topics_.vehicle_command()), [this](const dds::px4::VehicleCommand_& m, const auto&) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++stats_.commands_rx;
        if (logic_.on_command(now_s_, m)) ++stats_.commands_accepted;
      });
}

std::uint64_t Px4Emulator::px4_us(double t_s) const {
  return static_cast<std::uint64_t>(std::llround((config_.boot_time_s + t_s) * 1e6));
}

UavSetpointCommand Px4Emulator::step(double t_s, const UavPlant& uav) {
  const Eigen::Vector3d local = uav.position_ned_m() - config_.local_origin_in_world_m;
  const Eigen::Quaterniond q = uav.attitude();
  const Eigen::Vector3d w = uav.angular_rate_radps();
  dds::px4::VehicleOdometry_ odometry;
  odometry.timestamp(px4_us(t_s));
  odometry.timestamp_sample(px4_us(t_s));
  odometry.pose_frame(1);      // NED
  odometry.velocity_frame(1);  // NED
  for (int i = 0; i < 3; ++i) {
    odometry.position()[i] = static_cast<float>(local(i));
    odometry.velocity()[i] = static_cast<float>(uav.velocity_ned_mps()(i));
    odometry.angular_velocity()[i] = static_cast<float>(w(i));
    odometry.position_variance()[i] = 0.01f;
    odometry.orientation_variance()[i] = 1e-4f;
    odometry.velocity_variance()[i] = 0.01f;
  }
  odometry.q() = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
                  static_cast<float>(q.z())};
  odometry_writer_.write(odometry);

  std::lock_guard<std::mutex> lock(mutex_);
  now_s_ = t_s;
  ++stats_.odometry_tx;
  const UavSetpointCommand command = logic_.step(t_s, uav.position_ned_m(), uav.yaw_rad());
  if (t_s + 1e-9 >= next_status_s_) {
    dds::px4::VehicleStatus_ status;
    status.timestamp(px4_us(t_s));
    status.armed_time(px4_us(0.0));
    status.takeoff_time(px4_us(0.0));
    status.arming_state(logic_.armed() ? 2 : 1);
    status.nav_state_timestamp(px4_us(logic_.nav_state_since_s()));
    status.nav_state_user_intention(logic_.nav_state_user_intention());
    status.nav_state(logic_.nav_state());
    status_writer_.write(status);
    next_status_s_ = t_s + config_.status_period_s;
  }
  stats_.offboard_losses = logic_.offboard_losses();
  stats_.nav_state = logic_.nav_state();
  stats_.armed = logic_.armed();
  return command;
}

Px4Emulator::Stats Px4Emulator::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace tandem::sim
