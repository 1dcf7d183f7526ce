# A crowd of six random walkers in a cluttered lab.
name: movers_lab_crowd
world:
  generator: indoor_lab
  params: {size_x: 20, size_y: 14, boxes: 12, holes: 2}
movers:
  - {mode: random, count: 6, radius: 0.25, speed: 0.6, region: [1, 1, 19, 13]}
time_limit: 300
seed: 63
