# Cluttered indoor lab with 0.5 m boxes and unknown pits (paper Fig. 8, left).
name: indoor_cluttered_a
world:
  generator: indoor_lab
  params: {size_x: 30, size_y: 20, boxes: 40, holes: 8}
seed: 11
