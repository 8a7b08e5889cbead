name: sparse_blocks
description: "a few large blocks in open water"
seed: 21
area: {x_min_m: 0, x_max_m: 200, y_min_m: 0, y_max_m: 100}
start: {x_m: 15, y_m: 50, psi_rad: 0.0}
goal: {x_m: 120, y_m: 60, heading_free: true, tolerance_m: 2.0}
obstacles:
  - {kind: block, centre_m: [50, 52], size_m: [10, 8], yaw_rad: 0.4, height_m: 4.0, colour_rgb: [140, 130, 120]}
random_blocks: {count: 10, size_min_m: 6, size_max_m: 12, height_min_m: 2, height_max_m: 5, keep_clear_m: 12}
