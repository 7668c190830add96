# expect: sample.porosity: expected a number between 0.26 and 0.7, found 0.9
sample:
  porosity: 0.9
