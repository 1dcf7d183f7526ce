# Noisy, patchy undulating outdoor terrain (paper Fig. 8, middle), variant 3:
# Gaussian humps, rocks, unknown cells and patches, +-0.1 m noise.
name: outdoor_undulating_3
world:
  generator: outdoor
  params: {humps: 30, hump_height: 0.95, rocks: 15}
seed: 23
