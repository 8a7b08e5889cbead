# usv_node: planning and control of the USV.
node_name: usv_node
vehicle_id: usv1
heartbeat_period_s: 0.5
time_source: wall           # wall, or sim: follow tandem/clock and answer each vessel state (lockstep)
progress_log_period_s: 2.0    # a progress line in the log this often (0: never)
dds:
  domain_id: 0
  profile: loopback
vessel:
  params_file: vessel/otter.yaml
control:
  period_s: 0.1               # thruster commands at 10 Hz
  command_valid_for_s: 0.5    # the vessel zeroes thrust when commands stop this long
  state_timeout_s: 1.0
  default_cruise_speed_mps: 1.6
  goal_seeking:               # direct goal seeking, used while no plan exists
    heading_gain_nm_per_rad: 60.0
    yaw_rate_damping_nms: 40.0
    speed_gain_ns_per_m: 80.0
    slowdown_distance_m: 10.0
    max_heading_error_for_speed_rad: 1.2
  tracker: nmpc               # nmpc (the seed's tracker), pid (its PID + LOS baseline), path_follower
  path_following:             # look-ahead on the path (tracker: path_follower)
    lookahead_m: 6.0
    search_window_m: 15.0
map:                          # the operating area and the occupancy grid over it
  x_min_m: 0.0
  x_max_m: 200.0
  y_min_m: 0.0
  y_max_m: 100.0
  resolution_m: 0.25
  margin_m: 5.0               # the grid extends beyond the area (its edge is a wall)
  max_distance_m: 30.0        # distance field cap
  min_point_height_m: 0.0     # cloud points lower than this above the water are ignored
planning:                     # the lattice / Hybrid A* planner (usv_node/planning/README.md)
  planning_speed_mps: 1.6
  motion_model: dubins        # dubins (ahead only) or reeds_shepp
  hull_half_width_m: 0.54
  safety_margin_m: 1.0        # inflation = half-width + margin, for map and planner
  time_budget_s: 0.5
