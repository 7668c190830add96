# A small triaxial series (about 500 grains, seconds per test): three confining stresses on one
# bonded sample, curves, E50, Poisson ratio, brittleness index and a Mohr-Coulomb fit.
#   reactdem run inputs/examples/triaxial_small.yaml --out out/triaxial_small
scenario: triaxial
title: small bonded cylinder, three confining stresses
seed: 7
dem:
  density: 2650 kg/m3
  density_scaling: 100
  local_damping: 0.7
  contact: {law: linear, E: 1 GPa, kn_kt: 2.5, friction: 0.5}
  bond: {lambda: 0.5, E: 1 GPa, kn_kt: 2.5, tensile_strength: 10 MPa, shear_strength: 10 MPa, gap_tolerance: 0.05}
sample:
  shape: cylinder
  diameter: 0.5 mm
  height: 1.0 mm
  segments_z: 4
  segments_theta: 8
  diameter_min: 50 um
  diameter_max: 100 um
  porosity: 0.39
  seating_stress: 0.5 MPa
test:
  confining_stresses: [0.5 MPa, 2 MPa, 5 MPa]
  lateral: servo
  strain_rate: 20 /s
  strain_limit: 0.04
  stop_after_peak: 2.0
  history_interval: 200
output:
  snapshots: 3
