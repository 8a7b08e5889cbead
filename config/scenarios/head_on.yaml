# Open water, one vessel coming head-on down the route (Rule 14: both alter
# course to starboard and pass port to port).
name: head_on
description: "a vessel 10 x 4 m coming head-on down the route at 2 m/s"
seed: 71
area: {x_min_m: 0, x_max_m: 200, y_min_m: 0, y_max_m: 100}
start: {x_m: 15, y_m: 50, psi_rad: 0.0}
goal: {x_m: 175, y_m: 50, heading_free: true, tolerance_m: 2.0}
obstacles:
  - {kind: boat, name: oncoming, size_m: [10, 4], height_m: 2.5, colour_rgb: [40, 60, 150],
     path_m: [[190, 50], [5, 50]], speed_mps: 2.0, loop: false}
