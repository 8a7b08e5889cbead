# A harbour basin with piers reaching out from the quay, moored boats and a
# breakwater; the USV leaves its berth and crosses to the far side.
name: harbour
description: "piers from a quay, moored boats and a breakwater gap"
seed: 51
area: {x_min_m: 0, x_max_m: 200, y_min_m: 0, y_max_m: 100}
start: {x_m: 22, y_m: 15, psi_rad: 1.5708}
goal: {x_m: 170, y_m: 80, heading_free: true, tolerance_m: 2.0}
obstacles:
  - {kind: shoreline, name: quay, height_m: 2.0, colour_rgb: [150, 150, 145],
     polygon_m: [[0, 0], [200, 0], [200, 6], [0, 6]]}
  - {kind: pier, name: pier_1, centre_m: [12, 25], size_m: [3, 38], height_m: 1.2, colour_rgb: [140, 100, 60]}
  - {kind: pier, name: pier_2, centre_m: [32, 25], size_m: [3, 38], height_m: 1.2, colour_rgb: [140, 100, 60]}
  - {kind: pier, name: pier_3, centre_m: [60, 22], size_m: [3, 32], height_m: 1.2, colour_rgb: [130, 95, 55]}
  - {kind: pier, name: pier_4, centre_m: [90, 22], size_m: [3, 32], height_m: 1.2, colour_rgb: [130, 95, 55]}
  - {kind: boat, name: moored_1, centre_m: [40, 20], size_m: [3, 9], height_m: 1.5, colour_rgb: [230, 230, 235]}
  - {kind: boat, name: moored_2, centre_m: [68, 30], size_m: [3, 10], height_m: 1.8, colour_rgb: [200, 60, 50]}
  - {kind: boat, name: moored_3, centre_m: [82, 15], size_m: [3, 8], height_m: 1.5, colour_rgb: [40, 70, 160]}
  - {kind: shoreline, name: breakwater_west, height_m: 2.5, colour_rgb: [120, 115, 110],
     polygon_m: [[0, 60], [105, 60], [105, 66], [0, 66]]}
  - {kind: shoreline, name: breakwater_east, height_m: 2.5, colour_rgb: [120, 115, 110],
     polygon_m: [[125, 60], [200, 60], [200, 66], [125, 66]]}
