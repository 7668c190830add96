# expect: network.kind: reactive transport on a sample's pore network is not available in this release
scenario: transport
chemistry: {database: builtin, components: [Na, Cl, C, Ca]}
brine: {temperature: 50 degC, pressure: 10 MPa, molalities: {Na: 1, Cl: 1}, co2_saturated: true}
initial: {temperature: 50 degC, pressure: 10 MPa, molalities: {Na: 1, Cl: 1}}
kinetics:
  minerals:
    - {phase: Calcite, moles: 1 mol, area: 1e-3 m2, rate: {model: transition_state, preset: palandri_kharaka_calcite}}
network: {kind: sample}
transport: {time_per_shift: 60 s}
