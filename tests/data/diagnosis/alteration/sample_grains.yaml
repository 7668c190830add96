# The specimen of alteration/baseline_grains.yaml, which reads it as sample.file (sample_grains.h5):
# the seed, dem and sample sections that built the baseline's sample in place until 2026-12-25.
# `reactdem sample` on this file made sample_grains.h5 (../README.md: commands, provenance and why the
# tests read a file).
scenario: triaxial
seed: 5
dem:
  density: 2650 kg/m3
  density_scaling: 100
  local_damping: 0.7
  contact: {law: linear, E: 1 GPa, kn_kt: 2.5, friction: 0.5}
  bond: {lambda: 0.5, E: 1 GPa, kn_kt: 2.5, tensile_strength: 10 MPa, shear_strength: 10 MPa, gap_tolerance: 0.05,
         cement: calcite}
sample:
  shape: box
  size: [0.45 mm, 0.45 mm, 0.45 mm]
  diameter_min: 40 um
  diameter_max: 120 um
  porosity: 0.39
  seating_stress: 0.5 MPa
  calcite_grain_fraction: 0.1
  calcite_placement: random
