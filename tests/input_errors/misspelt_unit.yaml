# expect: test.confining_stress
# expect: did you mean 'MPa'
test:
  confining_stress: 6.9 Mpa
