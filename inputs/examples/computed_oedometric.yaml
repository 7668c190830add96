# Computed chemistry inside the coupler: CO2-saturated brine (1 mol/kg NaCl, 50 C, 10 MPa) flows
# along z through the pore network of a bonded box of about 350 grains held at 2 MPa under
# oedometric load (initial k0 0.3), dissolving the calcite cement of each bond at the rate its own
# pores' brine gives it (Palandri & Kharaka 2004, P_CO2 as fugacity). The pores start with
# calcite-equilibrated brine under 0.1 atm CO2. Each coupled step is one reactive-transport step on
# the network, the new cement radii, and a quasi-static relax. Chemistry is ~95 % of the cost.
#   reactdem run inputs/examples/computed_oedometric.yaml --out out/computed_oedometric
scenario: alteration
title: CO2 brine dissolving calcite bonds under oedometric load (computed chemistry)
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
  size: [0.5 mm, 0.5 mm, 0.5 mm]
  diameter_min: 50 um
  diameter_max: 100 um
  porosity: 0.39
  seating_stress: 0.5 MPa
boundary:
  path: oedometric
  axial_stress: 2 MPa
  initial_k0: 0.3
chemistry:
  mode: computed
  database: builtin
  components: [Na, Cl, C, Ca]
brine:                       # the inflowing brine
  temperature: 50 degC
  pressure: 10 MPa
  molalities: {Na: 1, Cl: 1}
  co2_saturated: true
initial:                     # in every pore at the start
  temperature: 50 degC
  pressure: 10 MPa
  molalities: {Na: 1, Cl: 1}
  co2_saturated: true
  co2_fugacity: 0.1 atm
  equilibrate_with: [Calcite]
kinetics:                    # the rate law; amounts and areas come from the network's surfaces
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
transport:
  pressure_drop: 0.5 Pa       # about 0.8 m/day Darcy velocity across 0.5 mm at k = 8.9e-12 m2 (cemented throats)
  max_step_pore_volumes: 0.1  # coupled steps of at most a tenth of a residence time (about 1.6 s here)
  dispersivity: 50 um
  diffusion_coefficient: 1e-9
alteration:
  duration: 2 min             # 55 steps, under a minute on 2 cores; permeability 8.86e-12 -> 9.23e-12 m2
  dt: 2 s
  max_radius_change: 0.05
output:
  snapshots: 4
