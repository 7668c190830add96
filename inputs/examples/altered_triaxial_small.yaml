# The seed paper's workflow on a small cylinder (about 500 grains, a minute): pore-filling calcite
# grains (10 %, in the largest pores) removed and every calcite bond thinned to half its section
# under isotropic stress, then a triaxial series on the unaltered and on the altered sample side
# by side (peak strength, E50, brittleness index, Mohr-Coulomb).
#   reactdem run inputs/examples/altered_triaxial_small.yaml --out out/altered_triaxial_small
scenario: alteration
title: small cylinder, grains removed and bonds thinned, then triaxial
seed: 7
dem:
  density: 2650 kg/m3
  density_scaling: 100
  local_damping: 0.7
  contact: {law: linear, E: 1 GPa, kn_kt: 2.5, friction: 0.5}
  bond: {lambda: 0.5, E: 1 GPa, kn_kt: 2.5, tensile_strength: 10 MPa, shear_strength: 10 MPa, gap_tolerance: 0.05,
         cement: calcite}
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
  calcite_grain_fraction: 0.1
  calcite_placement: largest_pores
boundary:
  path: isotropic
  axial_stress: 1 MPa
chemistry: {mode: prescribed}
prescribed:
  bond_area_rate: 0.05 /s     # half of every bond's section after 10 s
  cements: [calcite]
  grain_mineral: calcite
  remove_grains: true
alteration:
  duration: 10 s
  dt: 1 s
  max_radius_change: 0.05
then:
  triaxial:
    confining_stresses: [0.5 MPa, 2 MPa, 5 MPa]
    lateral: servo
    strain_rate: 20 /s
    strain_limit: 0.04
    stop_after_peak: 2.0
    history_interval: 200
output:
  snapshots: 3
