# expect: chem_brine_component.yaml:6:27: brine.molalities.Mg
# expect: component 'Mg' is not in chemistry.components
scenario: batch
chemistry: {components: [Na, Cl, C, Ca]}
brine:
  molalities: {Na: 1, Mg: 0.1}
kinetics:
  minerals:
    - {phase: Calcite, area: 0.01 m2, rate: {preset: palandri_kharaka_calcite}}
