# turtlebot3 world diagonal: from the top-left to the bottom-right corner of the hexagon
# through the 3 x 3 pillar grid (footprint 0.12 m as in turtlebot3_world.yaml).
# Start and goal chosen by hand.
# Referee: /work/shared/tools/footprint_optimum.py (radius 0.12 m) gives 4.344 m;
# time_limit = max(300, 4 x optimum / 0.5 m/s).
name: real_turtlebot3_diagonal
world:
  file: ../../shared/data/ros_maps/turtlebot3_world.yaml
start: [-1.5, 1.3, -0.733]
goal: [1.5, -1.4]
time_limit: 300
map: {side: 6}
robot: {footprint_radius: 0.12}
seed: 1
global: {prior_map: true}  # the map is known, as with a map server
