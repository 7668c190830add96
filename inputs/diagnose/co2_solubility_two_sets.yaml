# The CO2 solubility diagnosis on two independent measured sets (inputs/data/measured/README.md):
# Hou, Maitland & Trusler 2013 (2.5 and 4.0 mol/kg NaCl, 323-423 K) and Chabab et al. 2019
# (1.0-3.0 mol/kg, 323-373 K). Split by file: the salting-out fitted on one set is scored on the
# other, the check that a fix is not a fit to one laboratory.
# Run: reactdem diagnose inputs/diagnose/co2_solubility_two_sets.yaml --out out/diagnose_co2
study: diagnose
baseline: ../chem/batch_calcite.yaml
measured:
  - {file: ../data/measured/co2_solubility_nacl_hou2013.csv, kind: solubility, observables: [co2_molality]}
  - {file: ../data/measured/co2_solubility_nacl_chabab2019.csv, kind: solubility, observables: [co2_molality]}
split: {method: leave_one_condition_out, by: [file]}
