# The paper's area crossed end to end: a long mission through the blocks.
name: paper_long
description: "200 x 100 m with many blocks; a 180 m diagonal crossing"
seed: 12
area: {x_min_m: 0, x_max_m: 200, y_min_m: 0, y_max_m: 100}
start: {x_m: 8, y_m: 15, psi_rad: 0.3}
goal: {x_m: 190, y_m: 85, heading_free: true, tolerance_m: 2.0}
random_blocks: {count: 55, size_min_m: 3, size_max_m: 10, height_min_m: 1, height_max_m: 6, keep_clear_m: 10}
