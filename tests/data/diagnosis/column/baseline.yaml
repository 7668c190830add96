# The baseline of the column diagnosis tests: a short version of the PHREEQC kinetic calcite column
# (inputs/transport/column_kin.yaml): 8 cells x 1 cm, 1 kg of water each, 30 shifts of 60 s (3.75
# pore volumes), CO2-saturated 1 mol/kg NaCl brine at 50 C and 10 MPa flowing into cells of
# calcite-equilibrated brine (CO2(g) at SI -1) with 1e-3 mol of kinetic calcite of 1e-3 m2 per cell.
scenario: transport
title: short kinetic calcite column for the column diagnosis tests
chemistry:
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
      moles: 10 mol
      area_model: constant
      area: 1e-3 m2
      rate:
        model: transition_state
        preset: palandri_kharaka_calcite
        pco2: fugacity_atm
solver:
  rtol: 1e-8
  atol: 1e-15
network:
  kind: chain
  cells: 8
  length: 1 cm
  water_per_cell: 1 kg
transport:
  time_per_shift: 60 s
  shifts: 30
  dispersivity: 2 mm
  diffusion_coefficient: 1e-9
  correct_dispersion: true
  split: strang
output:
  plot: false
