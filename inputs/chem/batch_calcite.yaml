# Batch dissolution of calcite in a CO2-saturated 1 mol/kg NaCl brine at 50 C and 10 MPa: the
# PHREEQC 3 reference case tests/data/reference/phreeqc/cases/kin_calcite_A0.01_closed_phreeqc.pqi
# (same database content, gas removed after saturation, A = 0.01 m2 constant, Palandri & Kharaka
# 2004 acid + neutral + carbonate mechanisms times (1 - Omega), P_CO2 as fugacity in atm).
# Run: reactdem run inputs/chem/batch_calcite.yaml --out out/batch_calcite
scenario: batch
title: calcite in CO2-saturated brine, closed system
chemistry:
  database: builtin          # data/reactdem_co2brine.dat (subset of phreeqc.dat)
  components: [Na, Cl, C, Ca]
brine:
  temperature: 50 degC
  pressure: 10 MPa
  water: 1 kg
  molalities: {Na: 1, Cl: 1}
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
