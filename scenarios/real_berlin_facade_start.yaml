# Start close to a facade (a milder tight start): the start cell is one cell from the staircase facade of the block at the
# bottom right of Berlin_0_256; clearance 0.300 m to the nearest occupied cell square (the
# 0.2 m disc does not overlap it, but it is below 0.2 + 0.15 + 0.141 m); the way out leads
# west into the wide open street at x 28-33 m.
# Start from scripts/find_real_map_cases.py tight (Berlin, --resolution 0.2); goal chosen
# by hand in the open street to the west.
# Referee: /work/shared/tools/footprint_optimum.py (radius 0.2 m) gives 12.649 m;
# time_limit = max(300, 4 x optimum / 0.5 m/s).
name: real_berlin_facade_start
world:
  file: ../../shared/data/movingai/Berlin_0_256.map
  resolution: 0.2
start: [34.5, 5.5, 3.102]
goal: [22.0, 6.0]
time_limit: 300
seed: 1
global: {prior_map: true}  # the map is known, as with a map server
