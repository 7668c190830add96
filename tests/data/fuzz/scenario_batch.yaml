scenario: batch
chemistry: {database: builtin, components: [Na, Cl, C, Ca]}
brine:
  temperature: 50 degC
  pressure: 10 MPa
  molalities: {Na: 1, Cl: 1}
  co2_saturated: true
kinetics:
  minerals:
    - {phase: Calcite, moles: 0.01, area: 0.1 m2}
output: {times: [10 s, 100 s, 1000 s], plot: false}
