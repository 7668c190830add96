# expect: sample.diameter: the sample must be at least two of the largest grains across
sample:
  diameter: 150 um
  diameter_max: 100 um
