# expect: unknown_top_level.yaml:3:1: smaple: unknown key (did you mean 'sample'?)
scenario: compression
smaple:
  porosity: 0.4
