# Imazu encounter 20 (multi), scaled to the Otter: the targets' offsets from the
# own start / 100, their speeds x 0.17 (10 m/s -> 1.7 m/s), their courses kept. The own
# vessel heads north at 1.7 m/s; no target manoeuvres. docs/encounters.md.
name: imazu_20
description: "Imazu 20, multi: 1.70 m/s course 342 deg from 5.0 m N 27.0 m E; 0.85 m/s course 0 deg from 17.0 m N 0.0 m E; 1.70 m/s course 270 deg from 57.0 m N 64.0 m E"
seed: 120
area: {x_min_m: 0, x_max_m: 260, y_min_m: 0, y_max_m: 300}
start: {x_m: 20, y_m: 150, psi_rad: 0.0}
goal: {x_m: 220, y_m: 150, heading_free: true, tolerance_m: 2.0, cruise_speed_mps: 1.7}
obstacles:
  - {kind: boat, name: target_1, size_m: [6, 2.4], height_m: 2.0, colour_rgb: [40, 60, 150],
     path_m: [[25.00, 177.00], [260.00, 100.64]], speed_mps: 1.700, loop: false}
  - {kind: boat, name: target_2, size_m: [6, 2.4], height_m: 2.0, colour_rgb: [200, 50, 40],
     path_m: [[37.00, 150.00], [260.00, 150.00]], speed_mps: 0.850, loop: false}
  - {kind: boat, name: target_3, size_m: [6, 2.4], height_m: 2.0, colour_rgb: [235, 235, 240],
     path_m: [[77.00, 214.00], [77.00, 0.00]], speed_mps: 1.700, loop: false}
