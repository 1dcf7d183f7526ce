# Long street mission (> 180 m) on Boston_1_1024 across most of the map.
# Start and goal: Boston_1_1024.map.scen line index 2252 (0-based), scen optimal length
# 900.4 cells = 180.1 m.
# Referee: /work/shared/tools/footprint_optimum.py (radius 0.2 m) gives 180.072 m;
# time_limit = max(300, 4 x optimum / 0.5 m/s).
name: real_boston_scen_2252
world:
  file: ../../shared/data/movingai/Boston_1_1024.map
  resolution: 0.2
problem: {scen: ../../shared/data/movingai/Boston_1_1024.map.scen, index: 2252}
time_limit: 1450
map: {side: 12}
seed: 1
global: {prior_map: true}  # the map is known, as with a map server
