# otter_bridge: Tandem's vessel topics <-> the Otter's on-board system (OBS)
# over TCP (bridges/otter/otter_link.hpp). Against the simulator: sim_node
# with otter_emulator.enabled serves the OBS protocol on 127.0.0.1.
node_name: otter_bridge
vehicle_id: usv1
heartbeat_period_s: 0.5
dds:
  domain_id: 0
  profile: loopback
link:
  host: 127.0.0.1             # the OBS's IPv4 address (no names); the real Otter's is on its own network
  port: 2009
  origin_lat_deg: 63.4400     # the local plane's origin: the mission's (and the emulator's)
  origin_lon_deg: 10.3950
  max_surge_force_n: 239.36   # ThrusterCommand -> normalised PMARMAN (the default hull's limits)
  max_yaw_moment_nm: 52.70
  command_rate_hz: 10.0
  command_timeout_s: 0.5      # no ThrusterCommand this long: the OBS gets the abort (drift) command
  reconnect_initial_s: 0.5    # back-off after a failed connect or a drop, doubled up to reconnect_max_s
  reconnect_max_s: 5.0
max_state_age_s: 1.0          # older telemetry is not published as the vessel's state
max_command_future_s: 1.0     # a ThrusterCommand stamped further ahead is refused (one older than its valid_for_s too)
