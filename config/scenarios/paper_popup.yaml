# The paper's setting (paper.yaml, the same in everything else) with a block
# that turns up on the USV's route mid-mission: the USV must see it (range
# sensor, UAV) and replan around it.
#
# Where: the straight line from start to goal is blocked (block_0 at about
# 36 % of it, a random block at about 72 %), and at 60 % of it, (50, 51.2),
# there are only 3 m of water, off the route the USV sails (north of block_1,
# through (48, 65) and (59, 61)). So the block stands on that route where the
# water first opens out, about 35 s into the mission: centred at (64, 59),
# 1.2 m beside the route, 6.4 m from every other footprint and from the goal.
# It appears at 12 s, when the USV is at about (35, 55), some 30 m of route
# short of it. There is room round it on both sides (6.4 m to the random
# block south-west of it, open water north-east), and the longer route
# south of the middle blocks stays open.
#
# Obstacle keys for a time-limited obstacle (any kind): appears_at_s (default:
# there from the start) and disappears_at_s (default: never), seconds since
# the scenario started; the obstacle is in the world for
# appears_at_s <= t < disappears_at_s.
name: paper_popup
description: "paper, plus a 4 x 4 m block that appears on the USV's route at t = 12 s"
seed: 11
area: {x_min_m: 0, x_max_m: 200, y_min_m: 0, y_max_m: 100}
start: {x_m: 20, y_m: 50, psi_rad: 0.0}
goal: {x_m: 70, y_m: 52, heading_free: true, tolerance_m: 1.5}
obstacles:                     # the blocks that stand between start and goal
  - {kind: block, centre_m: [38, 50], size_m: [6, 5], yaw_rad: 0.2, height_m: 3.0, colour_rgb: [150, 140, 130]}
  - {kind: block, centre_m: [52, 58], size_m: [5, 8], yaw_rad: -0.3, height_m: 4.5, colour_rgb: [120, 100, 90]}
  - {kind: block, centre_m: [55, 43], size_m: [7, 4], yaw_rad: 0.5, height_m: 2.0, colour_rgb: [180, 170, 160]}
  - {kind: block, name: popup, centre_m: [64, 59], size_m: [4, 4], height_m: 2.5, colour_rgb: [170, 120, 90],
     appears_at_s: 12.0}
random_blocks: {count: 40, size_min_m: 3, size_max_m: 9, height_min_m: 1, height_max_m: 6, keep_clear_m: 8}
