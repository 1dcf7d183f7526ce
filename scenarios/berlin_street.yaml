# A Moving AI street map (Berlin_0_256) at 0.2 m per cell, start and goal
# taken from its benchmark problem file.
name: berlin_street
world:
  file: ../../shared/data/movingai/Berlin_0_256.map
  resolution: 0.2
problem: {scen: ../../shared/data/movingai/Berlin_0_256.map.scen, index: 100}
map: {side: 12}
seed: 42
