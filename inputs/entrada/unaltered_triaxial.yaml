# The seed paper's numerical experiment (Sun, Espinoza & Balhoff; ../shared/seed/, section 3.2):
# a 1.27 mm x 2.54 mm cylinder of grains with diameters uniform in 50-100 um, porosity 39 %
# (bonds not counted), rho = 2650 kg/m3, mu = 0.5, the same E and stiffness ratio for particles and
# bonds, confining stresses 0.69, 6.9 and 20.7 MPa held by 10 x 12 segmented servo walls.
# The paper reports 7928 particles and 23,178 bonds for this sample.
# The bond strengths, lambda and E below are NOT the paper's calibrated values (its table of
# micro-parameters is not in the pages available here); they are a plausible starting point.
#   reactdem run inputs/entrada/unaltered_triaxial.yaml --out out/entrada_unaltered
scenario: triaxial
title: Entrada Sandstone, unaltered, DEM-BPM triaxial series (seed paper)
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
test:
  confining_stresses: [0.69 MPa, 6.9 MPa, 20.7 MPa]
  lateral: servo
  strain_rate: 5 /s
  strain_limit: 0.05
  stop_after_peak: 1.5
  history_interval: 250
output:
  snapshots: 4
