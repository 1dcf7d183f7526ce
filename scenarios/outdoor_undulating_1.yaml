# Noisy, patchy undulating outdoor terrain (paper Fig. 8, middle), variant 1:
# Gaussian humps, rocks, unknown cells and patches, +-0.1 m noise.
name: outdoor_undulating_1
world:
  generator: outdoor
  params: {humps: 20, hump_height: 0.65, rocks: 9}
seed: 21
