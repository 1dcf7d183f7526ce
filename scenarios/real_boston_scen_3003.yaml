# Very long street mission (> 240 m) on Boston_1_1024.
# Start and goal: Boston_1_1024.map.scen line index 3003 (0-based), scen optimal length
# 1202.7 cells = 240.5 m.
# Referee: /work/shared/tools/footprint_optimum.py (radius 0.2 m) gives 241.810 m;
# time_limit = max(300, 4 x optimum / 0.5 m/s).
name: real_boston_scen_3003
world:
  file: ../../shared/data/movingai/Boston_1_1024.map
  resolution: 0.2
problem: {scen: ../../shared/data/movingai/Boston_1_1024.map.scen, index: 3003}
time_limit: 1950
map: {side: 12}
seed: 1
global: {prior_map: true}  # the map is known, as with a map server
