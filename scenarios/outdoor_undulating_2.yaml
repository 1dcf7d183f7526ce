# Noisy, patchy undulating outdoor terrain (paper Fig. 8, middle), variant 2:
# Gaussian humps, rocks, unknown cells and patches, +-0.1 m noise.
name: outdoor_undulating_2
world:
  generator: outdoor
  params: {humps: 25, hump_height: 0.8, rocks: 12}
seed: 22
