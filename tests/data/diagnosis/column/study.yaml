# The column diagnosis test study (tests/physics/test_diagnosis.cpp, Column*): effluent pH and Ca of
# the short kinetic calcite column at 15 times, alternate rows held out.
study: diagnose
baseline: baseline.yaml
measured:
  - {file: effluent.csv, kind: column, observables: [pH, Ca_molal]}
mechanisms: [inhibition, transport_limitation, carbonate_mechanism]
fit: {starts: 2, max_evaluations: 30, seed: 1}
plot: false
