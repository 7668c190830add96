# Batch dissolution of calcite in a CO2-saturated 3 mol/kg NaCl brine at 50 C and 10 MPa on
# PHREEQC's pitzer.dat (the Pitzer activity model, src/chem/pitzer.hpp; the database as shipped
# with PHREEQC 3, data/pitzer.dat, public domain). The equilibria of this
# model match PHREEQC's to 0.0004 pH and 0.006 % CO2 (tests/physics/test_chem_pitzer.cpp).
# Run: reactdem run inputs/chem/batch_calcite_pitzer.yaml --out out/batch_calcite_pitzer
scenario: batch
title: calcite in CO2-saturated 3 m NaCl brine, Pitzer model, closed system
chemistry:
  database: pitzer.dat       # data/pitzer.dat, shipped with the program
  components: [Na, Cl, C, Ca]
brine:
  temperature: 50 degC
  pressure: 10 MPa
  water: 1 kg
  molalities: {Na: 3, Cl: 3}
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
