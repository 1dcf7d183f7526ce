# Walkers across rough outdoor terrain with rocks.
name: movers_outdoor
world:
  generator: outdoor
  params: {humps: 20, hump_height: 0.65, rocks: 9}
movers:
  - {mode: random, count: 5, radius: 0.3, speed: 0.7, region: [1, 1, 29, 29]}
time_limit: 400
seed: 67
