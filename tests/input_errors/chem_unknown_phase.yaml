# expect: chem_unknown_phase.yaml:8:14: kinetics.minerals[0].phase
# expect: phase 'Calcit' is not in the chemical system (did you mean 'Calcite'
scenario: batch
chemistry:
  components: [Na, Cl, C, Ca]
kinetics:
  minerals:
    - phase: Calcit
      area: 0.01 m2
      rate: {preset: palandri_kharaka_calcite}
