# Noisy, patchy undulating outdoor terrain (paper Fig. 8, middle), variant 4:
# Gaussian humps, rocks, unknown cells and patches, +-0.1 m noise.
name: outdoor_undulating_4
world:
  generator: outdoor
  params: {humps: 35, hump_height: 1.1, rocks: 18}
seed: 24
