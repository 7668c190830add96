# expect: relax_method_typo.yaml:8:11: relax.method
# expect: expected one of damped, fire, found 'fier' (did you mean 'fire'?)
scenario: alteration
sample: {shape: box, size: [0.5 mm, 0.5 mm, 0.5 mm]}
boundary: {path: oedometric, axial_stress: 2 MPa}
prescribed: {bond_area_rate: 0.01 /s}
relax:
  method: fier
alteration: {duration: 10 s}
