# A fast boat, 4 m/s, coming head-on 2 m to starboard of the route: 5.7 m/s
# closing speed, so it crosses the camera's view in about 8 s.
name: fast_boat
description: "a boat at 4 m/s head-on, 2 m off the route"
seed: 132
area: {x_min_m: 0, x_max_m: 260, y_min_m: 0, y_max_m: 300}
start: {x_m: 20, y_m: 150, psi_rad: 0.0}
goal: {x_m: 220, y_m: 150, heading_free: true, tolerance_m: 2.0, cruise_speed_mps: 1.7}
obstacles:
  - {kind: boat, name: speedboat, size_m: [5, 2], height_m: 1.5, colour_rgb: [235, 235, 240],
     path_m: [[240, 152], [0, 152]], speed_mps: 4.0, loop: false}
