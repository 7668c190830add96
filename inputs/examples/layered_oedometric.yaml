# A reactive layer between inert strata (the seed paper's fracture-reactivation argument, section 4):
# a box of about 1000 grains under oedometric load; only the bonds of the middle third (by centre)
# dissolve. summary.json `alteration.layers` reports, per stratum, the bonds it held and those that
# broke in tension or shear as the load moved off the dissolving layer.
#   reactdem run inputs/examples/layered_oedometric.yaml --out out/layered
scenario: alteration
title: reactive middle layer between inert strata, oedometric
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
  size: [0.5 mm, 0.5 mm, 1.0 mm]
  diameter_min: 50 um
  diameter_max: 100 um
  porosity: 0.39
  seating_stress: 0.5 MPa
boundary:
  path: oedometric
  axial_stress: 5 MPa
  initial_k0: 0.5
chemistry: {mode: prescribed}
prescribed:
  bond_area_rate: 0.02 /s
  cements: [calcite]
  zone: {axis: z, from: 0.333, to: 0.667}
alteration:
  duration: 60 s             # the zone's cement is gone after about 50.5 s
  stop_when: cement_gone
  dt: 1 s
  max_radius_change: 0.05
output:
  snapshots: 4
