# The seed paper's sample (the 1.27 x 2.54 mm Entrada cylinder of about 7,900 grains, as
# unaltered_triaxial.yaml builds it) altered under oedometric load at reservoir conditions by
# computed chemistry: CO2-saturated 1 mol/kg NaCl brine (50 C, 10 MPa) flows along the axis through
# the sample's pore network, dissolving the calcite cement of every bond and the pore-filling
# calcite grains (5 % of the grains, in the largest pores; Palandri & Kharaka 2004, P_CO2 as
# fugacity). Vertical stress 20 MPa, rigid lateral wall (zero lateral strain).
# Hematite cement is NOT in this file yet: with a hematite surface (acid mechanism alone, or with
# the reductive CH4 mechanism of inputs/chem/batch_mixed.yaml) CVODE fails in the first step on a
# pore of the network (flag -1, too much work at t ~ 2e-8 s); to be mended in the kinetic cell.
# Cost: about 48,000 pores, roughly 20 s of chemistry per coupled step on 2 cores (0.42 ms per
# pore-step measured on the small example): hours for the cement to go. Not yet benchmarked.
#   reactdem run inputs/entrada/alteration_oedometric.yaml --out out/entrada_alteration
scenario: alteration
title: Entrada sample, CO2 brine dissolving calcite cement and pore-filling calcite, oedometric
seed: 1
dem:
  density: 2650 kg/m3
  density_scaling: 1000
  local_damping: 0.7
  contact: {law: linear, E: 3 GPa, kn_kt: 2.5, friction: 0.5}
  bond:
    lambda: 0.5
    radius_rule: mean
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
  path: oedometric
  axial_stress: 20 MPa
chemistry:
  mode: computed
  database: builtin
  components: [Na, Cl, C, Ca]
brine:
  temperature: 50 degC
  pressure: 10 MPa
  molalities: {Na: 1, Cl: 1}
  co2_saturated: true
initial:
  temperature: 50 degC
  pressure: 10 MPa
  molalities: {Na: 1, Cl: 1}
  co2_saturated: true
  co2_fugacity: 0.1 atm
  equilibrate_with: [Calcite]
kinetics:
  minerals:
    - phase: Calcite
      moles: 1 mol
      area: 1 m2
      rate: {model: transition_state, preset: palandri_kharaka_calcite, pco2: fugacity_atm}
solver:
  rtol: 1e-8
  atol: 1e-20
network:
  axis: z
  surfaces:
    - {phase: Calcite, on: bonds, mineral: calcite}
    - {phase: Calcite, on: grains, mineral: calcite}
transport:
  pressure_drop: 2.5 Pa        # about 1 kPa/m along the 2.54 mm axis
  dispersivity: 50 um
  diffusion_coefficient: 1e-9
alteration:
  duration: 30 d
  stop_when: cement_gone
  dt: 1 s
  max_radius_change: 0.02
output:
  snapshots: 6
