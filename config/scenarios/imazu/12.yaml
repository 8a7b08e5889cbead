# Imazu encounter 12 (multi), scaled to the Otter: the targets' offsets from the
# own start / 100, their speeds x 0.17 (10 m/s -> 1.7 m/s), their courses kept. The own
# vessel heads north at 1.7 m/s; no target manoeuvres. docs/encounters.md.
name: imazu_12
description: "Imazu 12, multi: 1.53 m/s course 320 deg from 25.6 m N 50.0 m E; 1.70 m/s course 45 deg from 7.1 m N -27.5 m E; 1.70 m/s course 180 deg from 141.2 m N 0.0 m E"
seed: 112
area: {x_min_m: 0, x_max_m: 260, y_min_m: 0, y_max_m: 300}
start: {x_m: 20, y_m: 150, psi_rad: 0.0}
goal: {x_m: 220, y_m: 150, heading_free: true, tolerance_m: 2.0, cruise_speed_mps: 1.7}
obstacles:
  - {kind: boat, name: target_1, size_m: [6, 2.4], height_m: 2.0, colour_rgb: [40, 60, 150],
     path_m: [[45.60, 200.00], [260.00, 20.10]], speed_mps: 1.530, loop: false}
  - {kind: boat, name: target_2, size_m: [6, 2.4], height_m: 2.0, colour_rgb: [200, 50, 40],
     path_m: [[27.10, 122.50], [204.60, 300.00]], speed_mps: 1.700, loop: false}
  - {kind: boat, name: target_3, size_m: [6, 2.4], height_m: 2.0, colour_rgb: [235, 235, 240],
     path_m: [[161.20, 150.00], [0.00, 150.00]], speed_mps: 1.700, loop: false}
