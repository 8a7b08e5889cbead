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
  altitude_m: 40.0            # above the water: the camera's footprint is 51 x 38 m
  lead_distance_m: 20.0       # ahead of the USV: along its plan (or its heading without one)
  follow_plan: true           # over the USV's plan, so the camera covers the corridor it is about to sail
  yaw_offset_deg: 90          # the image's long side along the course: the view reaches 46 m ahead and 6 m astern
perception:                   # segmentation -> image expansion -> clusters -> world points (uav_node/perception/)
  enabled: true
  source: dds                 # dds (CameraFrame from the simulator), video (video_uri), folder (images + poses.csv)
  calibration: camera/sim_downward.yaml   # intrinsics and T_uav_camera, for video and folder sources
  segmenter:
    kind: auto                # network (models/segmenter.onnx), classical, or auto (network if present)
    model_config: ../models/segmenter.yaml
    classical_config: ../models/classical_segmenter.yaml
    threads: 2
  expansion_margin_m: 0.0     # the paper's image expansion: the obstacle mask grown by this on the water; off, as the map's
                              # cells and the planner's safety margin cover the edges (0.25 closed 4 m gaps: docs/perception.md)
  min_cluster_px: 4           # smaller connected components are noise
  voxel_m: 0.25               # the published points are thinned on this grid
  depth_source: auto          # depth map of the frame, else stereo, else the water plane
