# Cement of a red sandstone in a CO2-charged reducing brine: calcite, dolomite and hematite dissolve
# together at 50 C, 10 MPa. Hematite dissolves by the acid and neutral mechanisms (Palandri &
# Kharaka 2004) to Fe(III) and by a reductive mechanism with dissolved CH4 as the reductant
# (the bleaching reaction of Wigley et al. 2012, written per mol of hematite), producing Fe(II).
# The reductive rate constant below is ILLUSTRATIVE (no published value for this mechanism is in
# ../shared/reference): 1e-9 mol m-2 s-1 per unit CH4 activity at 25 C, Ea 66.2 kJ/mol taken equal to
# the acid mechanism's.
# Run: reactdem run inputs/chem/batch_mixed.yaml --out out/batch_mixed
scenario: batch
title: calcite + dolomite + hematite (with reductive dissolution) in CO2-charged brine
chemistry:
  components: [Na, Cl, C, Ca, Mg, Fe(3), Fe(2), C(-4)]
brine:
  temperature: 50 degC
  pressure: 10 MPa
  molalities: {Na: 1, Cl: 1, C(-4): 0.01}
  co2_saturated: true
system: closed
kinetics:
  minerals:
    - phase: Calcite
      moles: 0.5 mol
      area_model: grain
      area: 0.005 m2
      rate: {preset: palandri_kharaka_calcite}
    - phase: Dolomite
      moles: 0.2 mol
      area_model: grain
      area: 0.05 m2
      rate: {preset: palandri_kharaka_dolomite_disordered}
    - phase: Hematite
      moles: 0.05 mol
      area_model: grain
      area: 1 m2
      reactions:
        - name: acid_neutral
          rate: {preset: palandri_kharaka_hematite}
        - name: reductive
          reaction: "Fe2O3 + 0.25 CH4 + 3.5 H+ = 2 Fe+2 + 0.25 CO3-2 + 2.25 H2O"
          rate:
            model: transition_state
            affinity: {none: true}
            mechanisms:
              - {name: reductive_CH4, log10_k25: -9.0, activation_energy: 66.2 kJ/mol, activities: {CH4: 1}}
output:
  time_grid: {from: 1 s, to: 1e8 s, per_decade: 10}
