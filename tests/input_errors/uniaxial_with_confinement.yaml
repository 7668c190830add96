# expect: test.confining_stress: must be 0 with lateral: free
test:
  lateral: free
  confining_stress: 1 MPa
