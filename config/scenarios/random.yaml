# A seeded random field of blocks: change the seed for a new terrain.
name: random
description: "seeded random blocks of mixed sizes, with current, wind and waves"
seed: 71
area: {x_min_m: 0, x_max_m: 200, y_min_m: 0, y_max_m: 100}
start: {x_m: 10, y_m: 10, psi_rad: 0.5}
goal: {x_m: 185, y_m: 88, heading_free: true, tolerance_m: 2.0}
random_blocks: {count: 70, size_min_m: 2, size_max_m: 12, height_min_m: 0.5, height_max_m: 8, keep_clear_m: 10}
disturbances:
  current: {mean_world_mps: [0.15, -0.05], variation_mps: 0.05, variation_period_s: 240}
  wind: {mean_speed_mps: 5.0, towards_rad: 1.2, gust_stddev_mps: 1.5}
  waves: {significant_height_m: 0.3, peak_period_s: 3.0, towards_rad: 1.0}
