# expect: dem.bond.cement_fractions.calcit: unknown key (did you mean 'calcite'?)
dem:
  bond:
    cement_fractions: {calcit: 0.6, hematite: 0.4}
