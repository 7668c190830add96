# expect: network.kind: a sample network needs either file: (a sample.h5 or a text packing) or build:
scenario: transport
chemistry: {database: builtin, components: [Na, Cl, C, Ca]}
brine: {temperature: 50 degC, pressure: 10 MPa, molalities: {Na: 1, Cl: 1}, co2_saturated: true}
initial: {temperature: 50 degC, pressure: 10 MPa, molalities: {Na: 1, Cl: 1}}
kinetics:
  minerals:
    - {phase: Calcite, moles: 1 mol, area: 1e-3 m2, rate: {model: transition_state, preset: palandri_kharaka_calcite}}
network: {kind: sample}
transport: {time_per_shift: 60 s}
