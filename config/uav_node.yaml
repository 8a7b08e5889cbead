# uav_node: the UAV as the USV's flying sensor.
node_name: uav_node
vehicle_id: uav1
usv_id: usv1                  # the vessel this UAV serves
heartbeat_period_s: 0.5
time_source: wall           # wall, or sim: follow tandem/clock and answer each vessel state (lockstep)
dds:
  domain_id: 0
  profile: loopback
guidance:
  period_s: 0.1
  state_timeout_s: 1.0
  altitude_m: 30.0            # above the water
  lead_distance_m: 10.0       # ahead of the USV along its heading
