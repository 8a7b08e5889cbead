# px4_bridge: Tandem's UAV topics <-> PX4's own DDS topics (uXRCE-DDS;
# bridges/px4/px4_offboard.hpp). Against the simulator: sim_node with
# px4_emulator.enabled serves them. On the drone: see docs/hardware_checklist.md.
node_name: px4_bridge
vehicle_id: uav1
heartbeat_period_s: 0.5
dds:
  domain_id: 0
  profile: loopback
px4_namespace: ""             # PX4's uXRCE-DDS namespace: "" -> rt/fmu/out/..., "px4_1" -> rt/px4_1/fmu/out/...
px4_origin_in_world_m: [0.0, 0.0, 0.0]  # PX4's EKF origin in Tandem's world NED (north, east, down)
stream_period_s: 0.05         # offboard heartbeat + trajectory setpoint at 20 Hz (PX4 needs >= 2 Hz)
clock_window_s: 5.0           # PX4's clock offset: the fastest sample over this window
mavlink:                      # addresses of the VehicleCommands the bridge sends
  target_system: 1
  target_component: 1
  source_system: 1
  source_component: 1
offboard:
  setpoint_timeout_s: 0.5     # no UavSetpoint this long: the stream stops and PX4 takes its failsafe
  odometry_timeout_s: 1.0     # no odometry this long: "no_px4", nothing streamed
  status_timeout_s: 2.0
  heartbeats_before_request: 10  # the stream runs this many periods before offboard is asked for
  request_offboard: true      # the simulator: ask PX4 for offboard. A real drone: false, the pilot switches
  request_arm: true           # the simulator only: a real drone is armed by its pilot
  request_retry_s: 1.0
