# Baseline of the batch diagnosis tests: calcite dissolving in a CO2-saturated 1 mol/kg NaCl brine
# at 2 MPa, closed system, Palandri & Kharaka (2004) rate, constant area. Less calcite (0.03 mol)
# than the brine can take up at equilibrium (about 0.02-0.03 mol/kg at 25-70 C), so the curve shows the far-from-
# equilibrium rate, the approach to equilibrium and the shrinking of the mineral.
scenario: batch
title: diagnosis test baseline, calcite in CO2 brine
chemistry:
  database: builtin
  components: [Na, Cl, C, Ca]
brine:
  temperature: 50 degC
  pressure: 2 MPa
  molalities: {Na: 1, Cl: 1}
  co2_saturated: true
system: closed
kinetics:
  minerals:
    - phase: Calcite
      moles: 0.03 mol
      area_model: constant
      area: 0.002 m2
      rate: {preset: palandri_kharaka_calcite}
solver:
  rtol: 1e-7
  atol: 1e-13
output:
  time_grid: {from: 1 s, to: 1e5 s, per_decade: 4}
  plot: false
