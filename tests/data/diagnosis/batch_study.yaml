# The batch study of the diagnosis tests: three temperatures, Ca, pH and dissolved inorganic carbon
# time series (the conditions and times of synthetic data made by `reactdem synthesize`).
study: diagnose
baseline: batch_base.yaml
measured:
  - {file: batch_25C.csv, kind: batch, observables: [Ca_molal, pH, C_molal]}
  - {file: batch_45C.csv, kind: batch, observables: [Ca_molal, pH, C_molal]}
  - {file: batch_70C.csv, kind: batch, observables: [Ca_molal, pH, C_molal]}
plot: false
