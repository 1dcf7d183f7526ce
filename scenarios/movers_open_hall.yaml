# People in an open hall (an occupancy map beside the scenario).
name: movers_open_hall
world:
  file: maps/open_hall.yaml
start: [2, 12, 0]
goal: [33, 16]
movers:
  - {mode: random, count: 6, radius: 0.3, speed: 0.7, region: [1, 1, 35, 23]}
map: {side: 9}
time_limit: 300
seed: 66
