name: wide_area
description: "a 400 x 150 m area, twice the default map's length: the goal lies outside usv_node's configured 200 x 100 m, which the scenario's own area replaces"
seed: 31
area: {x_min_m: 0, x_max_m: 400, y_min_m: 0, y_max_m: 150}
start: {x_m: 20, y_m: 75, psi_rad: 0.0}
goal: {x_m: 300, y_m: 120, heading_free: true, tolerance_m: 2.0}
obstacles:
  - {kind: block, centre_m: [120, 80], size_m: [10, 8], yaw_rad: 0.3, height_m: 4.0, colour_rgb: [140, 130, 120]}
  - {kind: block, centre_m: [240, 110], size_m: [8, 12], yaw_rad: -0.2, height_m: 3.0, colour_rgb: [120, 110, 100]}
