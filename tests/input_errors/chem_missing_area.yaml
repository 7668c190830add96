# expect: chem_missing_area.yaml:8:7: kinetics.minerals[0].area
# expect: missing
scenario: batch
chemistry:
  components: [Na, Cl, C, Ca]
kinetics:
  minerals:
    - phase: Calcite
      rate: {preset: palandri_kharaka_calcite}
