# The baseline of the triaxial diagnosis tests: a small bonded cylinder (about 170 grains, 0.35 x
# 0.7 mm; the triaxial_small example at a third of its volume), each test stopped shortly after its
# peak. The confining stress of each test is the measured point's (test.confining_stresses is
# replaced by the diagnosis).
scenario: triaxial
title: small bonded cylinder for the triaxial diagnosis tests
dem:
  density: 2650 kg/m3
  density_scaling: 100
  local_damping: 0.7
  contact: {law: linear, E: 1 GPa, kn_kt: 2.5, friction: 0.5}
  bond: {lambda: 0.5, E: 1 GPa, kn_kt: 2.5, tensile_strength: 10 MPa, shear_strength: 10 MPa, gap_tolerance: 0.05}
sample: {file: sample.h5, bonds: install}   # the specimen of sample.yaml (its seed and genesis: ../README.md)
test:
  confining_stresses: [1 MPa]
  lateral: servo
  strain_rate: 20 /s
  strain_limit: 0.04
  stop_after_peak: 1.3
  history_interval: 200
output:
  snapshots: 2
