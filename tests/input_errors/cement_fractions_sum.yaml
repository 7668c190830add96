# expect: dem.bond.cement_fractions: the fractions must add up to 1, they add up to 0.9
dem:
  bond:
    cement_fractions: {calcite: 0.6, hematite: 0.3}
