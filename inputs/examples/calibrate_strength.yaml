# Fit the bond tensile strength of triaxial_small.yaml to target peak strengths at its three
# confining stresses (targets a user would take from laboratory tests of the rock).
#   reactdem calibrate inputs/examples/calibrate_strength.yaml --out out/calibration
scenario: triaxial_small.yaml
set:
  test.strain_limit: 0.03
parameters:
  - {key: dem.bond.tensile_strength, unit: MPa, min: 4, max: 40, start: 10}
targets:
  peak_deviatoric_stress: [5 MPa, 7 MPa, 10 MPa]
optimizer: {algorithm: bobyqa, max_evaluations: 12, relative_tolerance: 1e-3}
