# The seed's comparison (its tables 1 and 2) on Tandem's scenarios: the four
# methods, three seeds each (the seed changes the sensors' noise and the
# disturbances), the UAV's map from ground-truth clouds of what its camera sees.
# bash: build/tools/run_experiments --experiment config/experiments/paper_table.yaml
name: paper_table
description: "LOP, GP+LOP, GOP+LOP and GOP+LP on the paper-like scenario and two others"
scenarios: [paper, sparse_blocks, narrow_channel]
methods: [LOP, GP+LOP, GOP+LOP, GOP+LP]
seeds: [1, 2, 3]
uav_map: truth        # truth (ground-truth clouds of the camera's view) or camera (the trained network)
timeout_s: 200        # simulated seconds per run
