# Ten random walkers, some brisk, in the larger lab.
name: movers_lab_dense
world:
  generator: indoor_lab
  params: {size_x: 30, size_y: 20, boxes: 25, holes: 4}
movers:
  - {mode: random, count: 6, radius: 0.25, speed: 0.5, region: [1, 1, 29, 19]}
  - {mode: random, count: 4, radius: 0.3, speed: 0.9, region: [1, 1, 29, 19]}
time_limit: 400
seed: 64
