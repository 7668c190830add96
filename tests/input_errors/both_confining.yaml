# expect: test.confining_stress: give either confining_stress (one test) or confining_stresses (a list), not both
test:
  confining_stress: 1 MPa
  confining_stresses: [1 MPa, 2 MPa]
