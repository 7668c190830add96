# expect: chem_bad_preset.yaml:10:22: kinetics.minerals[0].rate.preset
# expect: did you mean 'palandri_kharaka_calcite'
scenario: batch
chemistry:
  components: [Na, Cl, C, Ca]
kinetics:
  minerals:
    - phase: Calcite
      area: 0.01 m2
      rate: {preset: palandri_kharaka_calcit}
