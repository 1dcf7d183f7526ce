# Long street mission (> 180 m) on Boston_1_1024 whose straight-line sub-goal model gets
# trapped half way (at about (124, 114) m): a block facing the goal on a long route.
# Start and goal: Boston_1_1024.map.scen line index 2255 (0-based), scen optimal length
# 904.1 cells = 180.8 m.
# Referee: /work/shared/tools/footprint_optimum.py (radius 0.2 m) gives 180.799 m;
# time_limit = max(300, 4 x optimum / 0.5 m/s).
name: real_boston_scen_2255
world:
  file: ../../shared/data/movingai/Boston_1_1024.map
  resolution: 0.2
problem: {scen: ../../shared/data/movingai/Boston_1_1024.map.scen, index: 2255}
time_limit: 1450
map: {side: 12}
seed: 1
global: {prior_map: true}  # the map is known, as with a map server
