# A vessel that comes out from behind a block beside the route: hidden from
# the own range sensor by the block, and outside the camera's view until it
# is about 19 m from the route, it crosses from starboard towards the point
# the own vessel reaches at the same time.
name: behind_a_block
description: "a vessel crossing from starboard that comes out from behind a block 12 m off the route"
seed: 133
area: {x_min_m: 0, x_max_m: 260, y_min_m: 0, y_max_m: 300}
start: {x_m: 20, y_m: 150, psi_rad: 0.0}
goal: {x_m: 220, y_m: 150, heading_free: true, tolerance_m: 2.0, cruise_speed_mps: 1.7}
obstacles:
  - {kind: block, name: warehouse, centre_m: [96, 168], size_m: [12, 10], height_m: 8.0, colour_rgb: [120, 110, 100]}
  - {kind: boat, name: crosser, size_m: [6, 2.4], height_m: 2.0, colour_rgb: [40, 60, 150],
     path_m: [[100, 230], [100, 0]], speed_mps: 1.7, loop: false}
