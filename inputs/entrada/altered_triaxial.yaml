# The seed paper's comparison, computed (Sun, Espinoza & Balhoff, section 3.3): the 7,900-grain
# Entrada cylinder of unaltered_triaxial.yaml with 5 % pore-filling calcite grains, altered as the
# paper does by hand (those grains removed, every calcite bond thinned to half its section), then
# the triaxial series at 0.69, 6.9 and 20.7 MPa on the unaltered and on the altered sample side by
# side (summary.json triaxial.comparison, mohr_coulomb.unaltered/altered). The same micro-parameter
# caveat as unaltered_triaxial.yaml. Six triaxial tests on 7,900 grains: long (not benchmarked).
#   reactdem run inputs/entrada/altered_triaxial.yaml --out out/entrada_altered
scenario: alteration
title: Entrada Sandstone, altered (pore-filling calcite removed, bonds thinned), then the triaxial series beside the unaltered
seed: 1
dem:
  density: 2650 kg/m3
  density_scaling: 1000       # quasi-static loading: max inertia number is reported per test
  local_damping: 0.7
  contact: {law: linear, E: 3 GPa, kn_kt: 2.5, friction: 0.5}
  bond:
    lambda: 0.5
    radius_rule: mean          # seed paper eq. (1)
    E: 3 GPa
    kn_kt: 2.5
    tensile_strength: 25 MPa
    shear_strength: 25 MPa
    gap_tolerance: 0.05
    cement: calcite
sample:
  shape: cylinder
  diameter: 1.27 mm
  height: 2.54 mm
  segments_z: 10
  segments_theta: 12
  distribution: uniform
  diameter_min: 50 um
  diameter_max: 100 um
  porosity: 0.39
  seating_stress: 0.5 MPa
  calcite_grain_fraction: 0.05
  calcite_placement: largest_pores
boundary:
  path: isotropic              # the paper alters by hand; here under 0.69 MPa, the lowest sigma_3
  axial_stress: 0.69 MPa
chemistry: {mode: prescribed}
prescribed:                    # the seed's alterations: pore-filling calcite removed, bond area halved
  bond_area_rate: 0.05 /s
  cements: [calcite]
  grain_mineral: calcite
  remove_grains: true
alteration:
  duration: 10 s
  dt: 1 s
  max_radius_change: 0.05
then:
  triaxial:
    confining_stresses: [0.69 MPa, 6.9 MPa, 20.7 MPa]
    lateral: servo
    strain_rate: 5 /s
    strain_limit: 0.05
    stop_after_peak: 1.5
    history_interval: 250
output:
  snapshots: 4
