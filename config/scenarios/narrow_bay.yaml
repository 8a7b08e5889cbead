name: narrow_bay
description: "started 5 m from the closed end of a bay 8 m wide, heading into it: narrower than the 16 m a cruise U-turn needs, so the vessel turns on the spot or backs out"
seed: 43
area: {x_min_m: 0, x_max_m: 200, y_min_m: 0, y_max_m: 100}
start: {x_m: 55, y_m: 50, psi_rad: 0.0}
goal: {x_m: 12, y_m: 30, heading_free: true, tolerance_m: 2.0}
obstacles:
  - {kind: block, centre_m: [45.5, 45.5], size_m: [31, 1], yaw_rad: 0.0, height_m: 3.0, colour_rgb: [150, 140, 130]}
  - {kind: block, centre_m: [45.5, 54.5], size_m: [31, 1], yaw_rad: 0.0, height_m: 3.0, colour_rgb: [150, 140, 130]}
  - {kind: block, centre_m: [60.5, 50], size_m: [1, 10], yaw_rad: 0.0, height_m: 3.0, colour_rgb: [150, 140, 130]}
