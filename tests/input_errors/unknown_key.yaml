# expect: unknown_key.yaml:6:5: dem.bond.tensil_strength: unknown key (did you mean 'tensile_strength'?)
scenario: compression
dem:
  bond:
    lambda: 0.5
    tensil_strength: 10 MPa
