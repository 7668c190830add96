# Batch dissolution of hematite (acid + neutral mechanisms of Palandri & Kharaka 2004) in a
# CO2-saturated 1 mol/kg NaCl brine at 50 C and 10 MPa, closed system, A = 1 m2. Fe(III) is its own
# component (no redox coupling), as in the PHREEQC case kin_hematite_A1_closed_phreeqcNR.pqi.
# Run: reactdem run inputs/chem/batch_hematite.yaml --out out/batch_hematite
scenario: batch
title: hematite in CO2-saturated brine, closed system
chemistry:
  components: [Na, Cl, C, Fe(3)]
brine:
  temperature: 50 degC
  pressure: 10 MPa
  molalities: {Na: 1, Cl: 1}
  co2_saturated: true
kinetics:
  minerals:
    - phase: Hematite
      moles: 1 mol
      area: 1 m2
      rate: {model: transition_state, preset: palandri_kharaka_hematite}
solver:
  rtol: 1e-9
  atol: 1e-20
output:
  time_grid: {from: 1 ms, to: 1e6 s, per_decade: 10}
