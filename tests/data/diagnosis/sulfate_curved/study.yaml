# The curved sulfate term of the diagnosis tests: CO2 in 1 m Na2SO4 and in 3 m NaCl + 1 m Na2SO4 at
# five temperatures (323-423 K, 25 K apart) and 5 and 15 MPa, so that a fold of the
# leave-one-temperature-out split still holds four temperatures for the three parameters of
# co2_sulfate_interaction_curved (and the four of co2_sulfate_interaction_ternary, whose zeta term
# tells the two brines apart: m(Na+) m(SO4-2) = 2 and 5). brines.csv is the template (synthetic
# data replace its values). The baseline is the Pitzer brine scenario of inputs/chem.
study: diagnose
baseline: ../../../../inputs/chem/co2_brines_pitzer.yaml
measured:
  - {file: brines.csv, kind: solubility, observables: [co2_molality]}
split: {method: leave_one_condition_out, by: [temperature_K]}
mechanisms: [co2_sulfate_interaction, co2_sulfate_interaction_curved]
plot: false
