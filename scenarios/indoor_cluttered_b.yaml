# A denser, smaller lab: more boxes per square metre, more holes.
name: indoor_cluttered_b
world:
  generator: indoor_lab
  params: {size_x: 20, size_y: 14, boxes: 35, holes: 10, clear_radius: 1.2}
seed: 12
