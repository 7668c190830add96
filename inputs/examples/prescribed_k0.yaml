# Prescribed bond dissolution in a box under oedometric load (no chemistry): the check of
# Sac-Morane et al. 2024 (../shared/reference/published.md), who bond a cube, servo one lateral
# wall to a low k0 and fix it, then dissolve the cement: k0 rises as the bonds lose section.
# About 600 grains; every calcite bond loses 2 % of its initial section area per second for 40 s.
#   reactdem run inputs/examples/prescribed_k0.yaml --out out/prescribed_k0
scenario: alteration
title: prescribed bond dissolution, oedometric box from k0 = 0.2
seed: 11
dem:
  density: 2650 kg/m3
  density_scaling: 100
  local_damping: 0.7
  contact: {law: linear, E: 1 GPa, kn_kt: 2.5, friction: 0.5}
  bond: {lambda: 0.5, E: 1 GPa, kn_kt: 2.5, tensile_strength: 10 MPa, shear_strength: 10 MPa, gap_tolerance: 0.05,
         cement: calcite}
sample:
  shape: box
  size: [0.6 mm, 0.6 mm, 0.6 mm]
  diameter_min: 50 um
  diameter_max: 100 um
  porosity: 0.39
  seating_stress: 0.5 MPa
boundary:
  path: oedometric
  axial_stress: 2 MPa
  initial_k0: 0.2            # lateral walls servoed to 0.4 MPa after bonding, then fixed
chemistry: {mode: prescribed}
prescribed:
  bond_area_rate: 0.02 /s    # of each bond's initial section pi Rb0^2
  cements: [calcite]
alteration:
  duration: 40 s
  dt: 1 s
  max_radius_change: 0.05
output:
  snapshots: 5
