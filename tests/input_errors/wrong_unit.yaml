# expect: wrong_unit.yaml:4:13: sample.diameter
# expect: expected a unit of m: one of m, cm, mm, um
sample:
  diameter: 1.27 MPa
