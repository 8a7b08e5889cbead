# The paper's setting (paper.yaml, the same in everything else) with the goal
# moved mid-mission: at 12 s, when the USV is about 17 m along its route, the
# goal becomes (80, 65), 16.4 m beyond the first one (north-east of it), in
# open water 12.7 m from the nearest obstacle, reached by the same way out
# of the middle blocks (north of block_1) as the first goal.
#
# goal_changes: a list of {at_s, x_m, y_m} plus, optionally, psi_rad,
# heading_free, tolerance_m and cruise_speed_mps (absent: the goal's values);
# at_s (seconds since the scenario started) >= 0 and increasing, each point
# inside the area and on open water at its time. sim_node publishes each as
# goal 2, 3, ... when the simulation time passes its at_s.
name: paper_goal_change
description: "paper, with the goal moved 16 m further on at t = 12 s"
seed: 11
area: {x_min_m: 0, x_max_m: 200, y_min_m: 0, y_max_m: 100}
start: {x_m: 20, y_m: 50, psi_rad: 0.0}
goal: {x_m: 70, y_m: 52, heading_free: true, tolerance_m: 1.5}
goal_changes:
  - {at_s: 12.0, x_m: 80, y_m: 65}
obstacles:                     # the blocks that stand between start and goal
  - {kind: block, centre_m: [38, 50], size_m: [6, 5], yaw_rad: 0.2, height_m: 3.0, colour_rgb: [150, 140, 130]}
  - {kind: block, centre_m: [52, 58], size_m: [5, 8], yaw_rad: -0.3, height_m: 4.5, colour_rgb: [120, 100, 90]}
  - {kind: block, centre_m: [55, 43], size_m: [7, 4], yaw_rad: 0.5, height_m: 2.0, colour_rgb: [180, 170, 160]}
random_blocks: {count: 40, size_min_m: 3, size_max_m: 9, height_min_m: 1, height_max_m: 6, keep_clear_m: 8}
