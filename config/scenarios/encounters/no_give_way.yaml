# A vessel crossing from the own port beam that should give way (Rule 15: the
# own vessel is on its starboard side) and does not: it holds course and
# speed to a collision 60 m down the route, and the own vessel, standing on,
# must act when the other does not (Rule 17), never turning to port for it.
name: no_give_way
description: "a vessel from the port beam at 1.7 m/s that does not give way"
seed: 131
area: {x_min_m: 0, x_max_m: 260, y_min_m: 0, y_max_m: 300}
start: {x_m: 20, y_m: 150, psi_rad: 0.0}
goal: {x_m: 220, y_m: 150, heading_free: true, tolerance_m: 2.0, cruise_speed_mps: 1.7}
obstacles:
  - {kind: boat, name: crosser, size_m: [6, 2.4], height_m: 2.0, colour_rgb: [200, 50, 40],
     path_m: [[80, 90], [80, 300]], speed_mps: 1.7, loop: false}
