# expect: sample.file: sample file
# expect: not found; build one with 'reactdem sample SCENARIO.yaml --out DIR'
sample:
  file: no_such_sample.h5
