# expect: alteration_quasi_steady_acceleration.yaml:25:19: transport.quasi_steady.acceleration
# expect: expected a number between 1 and 1e+06, found 0.5
scenario: alteration
sample: {shape: box, size: [0.5 mm, 0.5 mm, 0.5 mm]}
boundary: {path: oedometric, axial_stress: 2 MPa}
dem:
  bond: {cement: calcite}
chemistry: {mode: computed, database: builtin, components: [Na, Cl, C, Ca]}
brine: {temperature: 50 degC, pressure: 10 MPa, molalities: {Na: 1, Cl: 1}, co2_saturated: true}
initial: {temperature: 50 degC, pressure: 10 MPa, molalities: {Na: 1, Cl: 1}, co2_saturated: true}
kinetics:
  minerals:
    - phase: Calcite
      moles: 1 mol
      area: 1 m2
      rate: {model: transition_state, preset: palandri_kharaka_calcite}
network:
  axis: z
  surfaces:
    - {phase: Calcite, on: bonds, mineral: calcite}
transport:
  pressure_drop: 0.5 Pa
  quasi_steady:
    spin_up_pore_volumes: 2
    acceleration: 0.5  # below 1 the solids would run behind the brine: refused
alteration: {duration: 10 s}
