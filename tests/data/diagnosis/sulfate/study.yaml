# The sulfate solubility study of the diagnosis tests: CO2 in 2 m NaCl, 1 m Na2SO4 and 3 m NaCl +
# 1 m Na2SO4 at 323, 373 and 423 K and 5 and 15 MPa (the conditions of synthetic data made by
# `reactdem synthesize`; brines.csv is the template). The NaCl-only points tell an ion-specific term
# (co2_sulfate_interaction) from one in the ionic strength (activity_model). The baseline is the
# Pitzer brine scenario of inputs/chem.
study: diagnose
baseline: ../../../../inputs/chem/co2_brines_pitzer.yaml
measured:
  - {file: brines.csv, kind: solubility, observables: [co2_molality]}
split: {method: leave_one_condition_out, by: [temperature_K]}   # the default would hold out every sulfate point at once
plot: false
