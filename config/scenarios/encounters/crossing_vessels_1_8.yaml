# crossing_vessels with the own vessel asked for 1.8 m/s.
name: crossing_vessels_1_8
description: "crossing_vessels with the own vessel asked for 1.8 m/s"
seed: 61
area: {x_min_m: 0, x_max_m: 200, y_min_m: 0, y_max_m: 100}
start: {x_m: 15, y_m: 50, psi_rad: 0.0}
goal: {x_m: 175, y_m: 50, heading_free: true, tolerance_m: 2.0, cruise_speed_mps: 1.8}
obstacles:
  - {kind: boat, name: ferry, size_m: [14, 5], height_m: 3.0, colour_rgb: [235, 235, 240],
     path_m: [[60, 95], [60, 5]], speed_mps: 2.0, loop: true}
  - {kind: boat, name: fishing_boat, size_m: [8, 3], height_m: 2.0, colour_rgb: [200, 50, 40],
     path_m: [[110, 5], [110, 95]], speed_mps: 1.2, loop: true}
  - {kind: boat, name: tug, size_m: [10, 4], height_m: 2.5, colour_rgb: [40, 60, 150],
     path_m: [[190, 20], [130, 80]], speed_mps: 2.5, loop: true}
  - {kind: block, name: beacon, centre_m: [90, 46], size_m: [3, 3], height_m: 2.0, colour_rgb: [200, 180, 40]}
disturbances:
  current: {mean_world_mps: [0.0, 0.1]}
