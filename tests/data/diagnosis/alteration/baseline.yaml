# The baseline of the alteration diagnosis tests (tests/physics/test_diagnosis_alteration.cpp): a
# small bonded box (about 240 grains, 10 % of them pore-filling calcite grains in the largest pores)
# under oedometric load; every calcite bond loses 2 % of its initial section per second for 30 s
# (prescribed dissolution, no chemistry). The grains do not dissolve in the baseline.
scenario: alteration
title: diagnosis baseline, small oedometric box, bonds dissolving
dem:
  density: 2650 kg/m3
  density_scaling: 100
  local_damping: 0.7
  contact: {law: linear, E: 1 GPa, kn_kt: 2.5, friction: 0.5}
  bond: {lambda: 0.5, E: 1 GPa, kn_kt: 2.5, tensile_strength: 10 MPa, shear_strength: 10 MPa, gap_tolerance: 0.05,
         cement: calcite}
sample: {file: sample.h5, bonds: install}   # the specimen of sample.yaml (its seed and genesis: ../README.md)
boundary:
  path: oedometric
  axial_stress: 2 MPa
  initial_k0: 0.2
chemistry: {mode: prescribed}
prescribed:
  bond_area_rate: 0.02 /s
  cements: [calcite]
alteration:
  duration: 30 s
  dt: 1 s
  max_radius_change: 0.05
output:
  snapshots: 2
