# set: dem.bond.lamda=0.3
# expect: --set dem.bond.lamda=0.3: dem.bond.lamda: unknown key (did you mean 'lambda'?)
scenario: compression
