# expect: negative_strength.yaml:5:23: dem.bond.tensile_strength
# expect: expected a pressure (stress) > 0 Pa, found -5e+06 Pa
dem:
  bond:
    tensile_strength: -5 MPa
