# usv_node: planning and control of the USV.
node_name: usv_node
vehicle_id: usv1
heartbeat_period_s: 0.5
time_source: wall           # wall, or sim: follow tandem/clock and answer each vessel state (lockstep)
progress_log_period_s: 2.0    # a progress line in the log this often (0: never)
state_file: ""                # the goal held and the next plan id, kept across restarts ("": none; on a vessel
                              # e.g. /var/lib/tandem/usv1_state.yaml; relative paths are from this file)
dds:
  domain_id: 0
  profile: loopback
vessel:
  params_file: vessel/otter.yaml
control:
  period_s: 0.1               # thruster commands at 10 Hz
  command_valid_for_s: 0.5    # the vessel zeroes thrust when commands stop this long
  state_timeout_s: 1.0
  default_cruise_speed_mps: 1.9  # a goal asking for no speed (0) is sailed at this (at most planning.planning_speed_mps)
  replan_lead_s: 0.05         # a replan starts where the tracked reference will be this far ahead (about a plan's time)
  replan_tracking_error_m: 1.5  # plan again from the hull's pose when the tracking error passes this; a hull this far behind the reference makes the reference wait
  wait_for_map_s: 5.0         # a new goal waits this long for the UAV's first cloud, then plans on range scans alone
  uav_node_name: uav_node     # its NodeStatus lost (liveliness, 1 s): the UAV is gone ...
  speed_without_uav_mps: 1.2  # ... and plans sail no faster than this on the last map and own scans, until it is back (0: no change)
  goal_seeking:               # the heading and speed loop of tracker: path_follower
    heading_gain_nm_per_rad: 60.0
    yaw_rate_damping_nms: 40.0
    speed_gain_ns_per_m: 80.0
    slowdown_distance_m: 10.0
    max_heading_error_for_speed_rad: 1.2
  current_estimator:          # the current the NMPC predicts with and adapts its reference to (usv_node/control/current_estimator.hpp)
    window_s: 2.0             # the model's prediction over this window against the measured track
    gain: 0.05                # share of the window's correction per 0.1 s (more reacts faster, and to noise)
  nmpc:
    horizon_steps: 50         # 2.5 s at 0.05 s (the paper's 30 are 1.5 s: at 1.9 m/s the hull then sees a turn too late)
  tracker: nmpc               # nmpc (the paper's tracker), pid (its PID + LOS baseline), path_follower
  path_following:             # look-ahead on the path (tracker: path_follower)
    lookahead_m: 6.0
    search_window_m: 15.0
map:                          # the operating area and the occupancy grid over it
  x_min_m: 0.0
  x_max_m: 200.0
  y_min_m: 0.0
  y_max_m: 100.0
  resolution_m: 0.25
  margin_m: 5.0               # the grid extends beyond the area, to map what is seen there
  geofence: true              # the area is a hard boundary: no plan takes the hull outside it
  max_memory_mib: 2048        # a goal's own area (MissionGoal.area_m) whose map needs more is refused (about 600 MiB per km^2 at 0.25 m)
  max_distance_m: 30.0        # distance field cap
  min_point_height_m: 0.0     # cloud points lower than this above the water are ignored
moving_obstacles:             # clusters and scans tracked (shared/tracking): what moves stays out of the static map
  enabled: true               # the tracker runs and publishes tandem/usv/tracks
  keep_apart: true            # true: moving tracks stay out of the static map and their swept footprints are kept
                              # out of instead (false: the tracker runs and publishes, every cluster is mapped)
  keep_out_lead_s: 10.0       # without predict: a moving track's footprint, swept this far ahead along its velocity,
                              # is kept out of (never over the vessel itself: it ends a hull radius and 0.5 m short of it)
  scan_lead_s: 1.0            # with predict: a scan's return in a moving footprint swept this far ahead is no static hit
  min_extent_m: 2.0           # ... and is at least this long and wide
  forget_history_s: 15.0      # when a track is flagged moving, the cells its clusters hit this long before are freed
  predict: true               # the planner keeps out of where moving tracks will be (planning.traffic); a plan they cross is replanned
  track_scans: false          # range scans into the tracker too (a wall's near side moves with the vessel)
  moving_on_speed_mps: 0.4    # a confirmed track faster than this (and 2 sigma) is moving ...
  moving_off_speed_mps: 0.25  # ... and static again below this
  max_target_speed_mps: 8.0   # no vessel in the harbour is faster (15.5 kn): a pair implying more is no pair
  confirm_hits: 3             # confirmed with 3 hits in 5 frames in view
  confirm_window: 5
inputs:                       # what an ObstacleCloud or MissionGoal must satisfy, else it is refused (counted, logged)
  max_cloud_points: 200000    # more in one cloud: refused
  max_cloud_age_s: 5.0        # its camera frame older than this: stale
  max_future_s: 0.5           # stamped further ahead than this: future (clocks apart, or forged)
  area_margin_m: 100.0        # a point further outside the map area: refused (goals must be inside the area)
goals:                        # which MissionGoal is taken: the newest stamp wins (docs/contract.md, "Goals")
  max_future_s: 2.0           # stamped further ahead of the node's clock than this: refused (future)
  max_age_s: 3600.0           # stamped longer ago than this: refused (stale; 0: no limit)
  settle_s: 1.0               # at start, latched goals are gathered this long before the newest is taken (wall time only)
planning:                     # the lattice / Hybrid A* planner (usv_node/planning/README.md)
  planning_speed_mps: 1.9     # the turning radius is derived at this speed, and no trajectory is planned faster (the paper's mean speed is 1.675 m/s)
  motion_model: dubins        # dubins (ahead only) or reeds_shepp
  hull_half_width_m: 0.54
  safety_margin_m: 1.0        # inflation = half-width + margin, for map and planner
  escape_min_clearance_m: 0.1 # a start inside the margin (an obstacle came closer) plans with the clearance it has, down to half-width + this
  time_budget_s: 0.5
  traffic:                    # moving tracks predicted at constant velocity: each motion keeps out of them at the time the hull gets there
    margin_m: 3.0             # between the hull's disc and the vessel's (half its diagonal), besides the uncertainty
    sigmas: 1.0               # plus this many standard deviations of the predicted position (growing with the time ahead)
    max_uncertainty_m: 4.0    # ... up to this (later plans, made as the vessel comes closer, know it better)
    horizon_s: 40.0           # predictions further ahead are not checked
optimisation:                 # the paper's GOP against the hull dynamics (usv_node/optimisation/trajectory_optimiser.hpp)
  enabled: true               # false: track the planner's trajectory as it is
  w_state: [50, 50, 20, 15, 15, 15]   # W_x over x, y, psi, u, v, r
  w_tau: [5, 5]               # W_tau over tau_u, tau_r
  w_tau_rate: [3, 3]          # W_u over the control's change per step
  control_block_steps: 4      # thrust corrections held over 4 x 0.05 s
  thrust_reserve_n: 30        # per propeller, kept back from its limits for the tracker's corrections
  max_time_s: 0.2             # a time-out returns the best feasible trajectory found
