# Two shorelines leave a 14 m wide channel with a dog-leg in it.
name: narrow_channel
description: "a narrow channel between shorelines, with a bend"
seed: 41
area: {x_min_m: 0, x_max_m: 200, y_min_m: 0, y_max_m: 100}
start: {x_m: 10, y_m: 50, psi_rad: 0.0}
goal: {x_m: 180, y_m: 62, heading_free: true, tolerance_m: 2.0}
obstacles:
  - {kind: shoreline, name: north_bank, height_m: 2.5, colour_rgb: [90, 120, 60],
     polygon_m: [[0, 57], [80, 57], [110, 69], [200, 69], [200, 100], [0, 100]]}
  - {kind: shoreline, name: south_bank, height_m: 2.0, colour_rgb: [110, 110, 70],
     polygon_m: [[0, 0], [200, 0], [200, 55], [115, 55], [85, 43], [0, 43]]}
  - {kind: block, name: channel_buoy_rock, centre_m: [140, 63], size_m: [3, 3], height_m: 1.2, colour_rgb: [80, 80, 80]}
