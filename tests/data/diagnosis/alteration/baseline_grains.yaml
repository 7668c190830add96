# The second baseline of the alteration diagnosis tests (tests/physics/test_diagnosis_alteration.cpp):
# a small bonded box (about 190 grains of 40-120 um, a factor of 3 in size, 10 % of them
# pore-filling calcite grains placed at random) under oedometric load; every calcite bond loses 2 %
# of its initial section per second for 30 s and every pore-filling grain 0.3 % of its radius per
# second, the same fraction whatever its size (prescribed dissolution, no chemistry). The
# size-selective tests hide a size exponent; on the first baseline's 50-100 um grains its largest
# effect was 2 sigma RMS at the tests' noise.
scenario: alteration
title: diagnosis baseline, small oedometric box, bonds and grains dissolving
dem:
  density: 2650 kg/m3
  density_scaling: 100
  local_damping: 0.7
  contact: {law: linear, E: 1 GPa, kn_kt: 2.5, friction: 0.5}
  bond: {lambda: 0.5, E: 1 GPa, kn_kt: 2.5, tensile_strength: 10 MPa, shear_strength: 10 MPa, gap_tolerance: 0.05,
         cement: calcite}
sample: {file: sample_grains.h5, bonds: install}   # the specimen of sample_grains.yaml (its seed and genesis: ../README.md)
boundary:
  path: oedometric
  axial_stress: 2 MPa
  initial_k0: 0.2
chemistry: {mode: prescribed}
prescribed:
  bond_area_rate: 0.02 /s
  cements: [calcite]
  grain_mineral: calcite
  grain_radius_rate: 0.003 /s
alteration:
  duration: 30 s
  dt: 1 s
  max_radius_change: 0.05
output:
  snapshots: 2
