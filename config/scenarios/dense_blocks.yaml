name: dense_blocks
description: "many small blocks close together: little room to turn"
seed: 31
area: {x_min_m: 0, x_max_m: 200, y_min_m: 0, y_max_m: 100}
start: {x_m: 10, y_m: 50, psi_rad: 0.0}
goal: {x_m: 110, y_m: 50, heading_free: true, tolerance_m: 2.0}
random_blocks: {count: 140, size_min_m: 2, size_max_m: 5, height_min_m: 0.8, height_max_m: 4, keep_clear_m: 6}
