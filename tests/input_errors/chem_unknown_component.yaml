# expect: chem_unknown_component.yaml:5:15: chemistry.components
# expect: component 'Caa' has no SOLUTION_MASTER_SPECIES entry (did you mean 'Ca'
scenario: batch
chemistry:
  components: [Na, Cl, C, Caa]
kinetics:
  minerals:
    - {phase: Calcite, area: 0.01 m2, rate: {preset: palandri_kharaka_calcite}}
