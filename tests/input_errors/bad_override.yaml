# set: dem.bond.lambda=-1
# expect: --set dem.bond.lambda=-1: dem.bond.lambda: expected a number >= 0, found -1
scenario: compression
