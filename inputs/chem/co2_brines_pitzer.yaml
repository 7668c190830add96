# A CO2-saturated brine of NaCl, KCl and Na2SO4 on PHREEQC's pitzer.dat, with calcite reacting:
# the baseline of the CO2-solubility diagnosis across brines (inputs/diagnose/co2_solubility_brines.yaml),
# whose measured conditions set the temperature, pressure and salts (nacl_molal, kcl_molal,
# na2so4_molal -> Na, Cl, K, S). As a run of its own it is batch_calcite_pitzer.yaml with K and S
# among the components and a 2 m NaCl + 0.5 m KCl + 0.25 m Na2SO4 brine.
# Run: reactdem run inputs/chem/co2_brines_pitzer.yaml --out out/co2_brines_pitzer
scenario: batch
title: calcite in a CO2-saturated NaCl + KCl + Na2SO4 brine, Pitzer model, closed system
chemistry:
  database: pitzer.dat       # data/pitzer.dat, shipped with the program
  components: [Na, K, Cl, S, C, Ca]
brine:
  temperature: 50 degC
  pressure: 10 MPa
  water: 1 kg
  molalities: {Na: 2.5, K: 0.5, Cl: 2.5, S: 0.25}
  co2_saturated: true        # CO2(g) + H2O(g) gas at 10 MPa, Peng-Robinson
system: closed
kinetics:
  minerals:
    - phase: Calcite
      moles: 1 mol
      area_model: constant
      area: 0.01 m2
      rate:
        model: transition_state
        preset: palandri_kharaka_calcite
        pco2: fugacity_atm
solver:
  rtol: 1e-9
  atol: 1e-15
output:
  time_grid: {from: 1 ms, to: 1e6 s, per_decade: 10}
