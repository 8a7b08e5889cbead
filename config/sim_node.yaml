# sim_node: the simulated world (Otter, UAV, camera, range sensor, obstacles).
node_name: sim_node
vehicle_id: usv1              # the simulated vessel's id (headers of VesselState)
uav_id: uav1
heartbeat_period_s: 0.5
dds:
  domain_id: 0                # TANDEM_DOMAIN_ID or --domain override this
  profile: loopback           # loopback (default), udp_loopback, or field (real networks)
scenario: scenarios/paper.yaml   # relative to this file; --scenario overrides
publish_goal: true            # stand in for the operator: publish the scenario's goal (and goal changes)
ground_truth_obstacles:       # the true obstacles in the camera's view, as ObstacleClouds
  enabled: false              # (source GROUND_TRUTH): a perfect perception, for runs without uav_node's
  period_s: 0.5
  spacing_m: 0.25
vessel:
  params_file: vessel/otter.yaml
simulation:
  mode: realtime              # realtime, or lockstep (waits for usv_node's command each period)
  real_time_factor: 1.0
  internal_step_s: 0.01       # RK4 step of hull and UAV
  state_period_s: 0.05        # VesselState (true + estimated), UavState, Clock at 20 Hz
  camera_period_s: 0.1        # CameraFrame at 10 Hz (0: camera off)
  scan_period_s: 0.1          # RangeScan at 10 Hz (0: off)
  command_watchdog_s: 0.5     # no ThrusterCommand this long: zero thrust
  lockstep_period_s: 0.1
  lockstep_timeout_s: 2.0     # wall time to wait for each answer
  lockstep_wait_for_usv_s: 10.0  # wall time to wait for usv_node at start
  duration_s: 0               # simulated seconds; 0: until stopped
camera:                       # the UAV's downward camera
  width_px: 640
  height_px: 480
  fx_px: 500.0
  fy_px: 500.0
  stereo_baseline_m: 0.0      # > 0: also a rectified right image
  noise_stddev: 2.5           # 8-bit counts
uav:
  start_altitude_m: 40.0
  follow_altitude_m: 40.0     # until a UavSetpoint arrives, the UAV flies over the USV ...
  follow_lead_distance_m: 20.0  # ... this far ahead of it
  max_horizontal_speed_mps: 10.0
  max_vertical_speed_mps: 3.0
  max_acceleration_mps2: 4.0
  sway_stddev_rad: 0.03       # attitude sway: the camera is never perfectly nadir
range_sensor:                 # the USV's own low sensor
  height_m: 1.0
  range_max_m: 40.0
  field_of_view_deg: 180.0
  beams: 181
  range_noise_stddev_m: 0.02
navigation_noise:             # what the USV's GNSS / IMU report (tandem/usv/state)
  position_stddev_m: 0.02
  heading_stddev_rad: 0.005
  velocity_stddev_mps: 0.02
propulsion:                   # energy meter (actuator-disk power / efficiency)
  propeller_diameter_m: 0.2
  drive_efficiency: 0.5
otter_emulator:               # the Otter's own TCP interface, for the hardware bridge
  enabled: false
  port: 2009                  # on 127.0.0.1 only
  telemetry_rate_hz: 10.0
px4_emulator:                 # the UAV behind PX4's own DDS topics, for px4_bridge
  enabled: false              # true: no tandem/uav/state or setpoint here; px4_bridge carries them
  px4_namespace: ""           # PX4's uXRCE-DDS namespace (topics rt/<namespace>/fmu/...)
  local_origin_in_world_m: [0.0, 0.0, 0.0]  # PX4's EKF origin in the world NED (px4_bridge must agree)
  boot_time_s: 37.0           # PX4's clock (microseconds since its boot) at the simulation's start
  offboard_loss_timeout_s: 1.0  # PX4's COM_OF_LOSS_T: no offboard heartbeat this long -> hold
  status_period_s: 0.2
