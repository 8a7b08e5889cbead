# Imazu encounter 1 (head-on), scaled to the Otter: the targets' offsets from the
# own start / 100, their speeds x 0.17 (10 m/s -> 1.7 m/s), their courses kept. The own
# vessel heads north at 1.7 m/s; no target manoeuvres. docs/encounters.md.
name: imazu_01
description: "Imazu 1, head-on: 1.70 m/s course 180 deg from 130.6 m N 0.0 m E"
seed: 101
area: {x_min_m: 0, x_max_m: 260, y_min_m: 0, y_max_m: 300}
start: {x_m: 20, y_m: 150, psi_rad: 0.0}
goal: {x_m: 220, y_m: 150, heading_free: true, tolerance_m: 2.0, cruise_speed_mps: 1.7}
obstacles:
  - {kind: boat, name: target_1, size_m: [6, 2.4], height_m: 2.0, colour_rgb: [40, 60, 150],
     path_m: [[150.60, 150.00], [0.00, 150.00]], speed_mps: 1.700, loop: false}
