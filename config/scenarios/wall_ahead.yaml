name: wall_ahead
description: "started 4 m in front of a wall across the bow: too close for the cruise turn, so the vessel turns on the spot or backs out first"
seed: 41
area: {x_min_m: 0, x_max_m: 200, y_min_m: 0, y_max_m: 100}
start: {x_m: 20, y_m: 50, psi_rad: 0.0}
goal: {x_m: 70, y_m: 50, heading_free: true, tolerance_m: 2.0}
obstacles:
  - {kind: block, centre_m: [25.5, 50], size_m: [2, 30], yaw_rad: 0.0, height_m: 3.0, colour_rgb: [150, 140, 130]}
