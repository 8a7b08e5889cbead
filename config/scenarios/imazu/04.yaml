# Imazu encounter 4 (crossing, stand on), scaled to the Otter: the targets' offsets from the
# own start / 100, their speeds x 0.17 (10 m/s -> 1.7 m/s), their courses kept. The own
# vessel heads north at 1.7 m/s; no target manoeuvres. docs/encounters.md.
name: imazu_04
description: "Imazu 4, crossing, stand on: 1.70 m/s course 40 deg from 25.6 m N -55.0 m E"
seed: 104
area: {x_min_m: 0, x_max_m: 260, y_min_m: 0, y_max_m: 300}
start: {x_m: 20, y_m: 150, psi_rad: 0.0}
goal: {x_m: 220, y_m: 150, heading_free: true, tolerance_m: 2.0, cruise_speed_mps: 1.7}
obstacles:
  - {kind: boat, name: target_1, size_m: [6, 2.4], height_m: 2.0, colour_rgb: [40, 60, 150],
     path_m: [[45.60, 95.00], [260.00, 274.90]], speed_mps: 1.700, loop: false}
