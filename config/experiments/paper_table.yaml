# The paper's comparison (its tables 1 and 2) on Tandem's scenarios: the four
# methods, three seeds each (the random seed changes the sensors' noise and the
# disturbances), the UAV's map from ground-truth clouds of what its camera
# sees; then variants beyond the paper, each a block of runs of its own.
# bash scripts/run_experiments.sh (or build/tools/run_experiments --experiment <this file>)
name: paper_table
description: "LOP, GP+LOP, GOP+LOP and GOP+LP on the paper-like scenario and two others"
scenarios: [paper, sparse_blocks, narrow_channel]
methods: [LOP, GP+LOP, GOP+LOP, GOP+LP]
seeds: [1, 2, 3]
uav_map: truth        # truth (ground-truth clouds of the camera's view) or camera (the trained network)
timeout_s: 200        # simulated seconds per run
variants:
  - name: network
    description: "the UAV maps with its trained network instead of ground truth"
    scenarios: [paper]
    methods: [GOP+LOP]
    seeds: [1]
    uav_map: camera
  - name: current
    description: "a 0.3 m/s current across the route"
    scenarios: [paper]
    methods: [GOP+LOP, GOP+LP]
    seeds: [1, 2, 3]
    disturbances: {current: {mean_world_mps: [0.0, 0.3]}}
  - name: current_waves
    description: "the same current and waves of 0.3 m significant height on the beam"
    scenarios: [paper]
    methods: [GOP+LOP, GOP+LP]
    seeds: [1, 2, 3]
    disturbances:
      current: {mean_world_mps: [0.0, 0.3]}
      waves: {significant_height_m: 0.3, peak_period_s: 3.0, towards_rad: 1.57}
  - name: moving_vessels
    description: "three vessels crossing a 160 m route"
    scenarios: [crossing_vessels]
    methods: [GOP+LOP]            # long missions with many replans: the paper's method only
    seeds: [1, 2, 3]
figures: {scenario: paper, seed: 1}   # trajectories.png and trackers.png from these runs
encounters:                   # the encounter scenarios scored by the rules of the road (docs/encounters.md)
  uav_maps: [truth, camera]   # each scenario with the true map, then with the network's
  figure_of: [imazu/01, imazu/02, imazu/10, crossing_vessels]   # encounters.png: a row each, a column per map
  timeout_s: 250              # simulated seconds per run
