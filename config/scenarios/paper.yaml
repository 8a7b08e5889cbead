# The paper's setting: a 200 x 100 m area with many block obstacles, and
# a crossing of about 50 m between them (its tables report ~53 m paths).
name: paper
description: "200 x 100 m with many blocks; start and goal about 50 m apart"
seed: 11
area: {x_min_m: 0, x_max_m: 200, y_min_m: 0, y_max_m: 100}
start: {x_m: 20, y_m: 50, psi_rad: 0.0}
goal: {x_m: 70, y_m: 52, heading_free: true, tolerance_m: 1.5}
obstacles:                     # the blocks that stand between start and goal
  - {kind: block, centre_m: [38, 50], size_m: [6, 5], yaw_rad: 0.2, height_m: 3.0, colour_rgb: [150, 140, 130]}
  - {kind: block, centre_m: [52, 58], size_m: [5, 8], yaw_rad: -0.3, height_m: 4.5, colour_rgb: [120, 100, 90]}
  - {kind: block, centre_m: [55, 43], size_m: [7, 4], yaw_rad: 0.5, height_m: 2.0, colour_rgb: [180, 170, 160]}
random_blocks: {count: 40, size_min_m: 3, size_max_m: 9, height_min_m: 1, height_max_m: 6, keep_clear_m: 8}
