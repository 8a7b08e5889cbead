# sim_node: the simulated world.
node_name: sim_node
vehicle_id: usv1            # the simulated vessel's id (headers of VesselState)
uav_id: uav1
heartbeat_period_s: 0.5
dds:
  domain_id: 0              # TANDEM_DOMAIN_ID or --domain override this
  profile: loopback         # loopback (default), udp_loopback, or field (real networks)
vessel:
  params_file: vessel/otter.yaml   # relative to this file
  initial: {x_m: 0.0, y_m: 0.0, psi_rad: 0.0, u_mps: 0.0}
simulation:
  internal_step_s: 0.01     # RK4 step of the hull
  publish_period_s: 0.05    # VesselState and Clock at 20 Hz
  real_time_factor: 1.0
goal:                       # the operator's goal, published at start (transient-local)
  publish: true
  x_m: 40.0
  y_m: 15.0
  heading_free: true
  tolerance_m: 2.0
  cruise_speed_mps: 1.6
