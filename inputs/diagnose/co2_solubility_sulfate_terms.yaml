# The CO2 solubility of the Pitzer model (PHREEQC's pitzer.dat) against six measured sets (239 points) in
# NaCl, KCl, Na2SO4 and NaCl + Na2SO4 brines, 303-423 K, 0.5-40 MPa (inputs/data/measured/README.md):
# Hou, Maitland & Trusler 2013 NaCl (Table 2) and KCl (Table 3), Chabab et al. 2019 NaCl,
# dos Santos et al. 2021 (6 m NaCl; 3 m NaCl + 1 m Na2SO4), five laboratories' 323 K points in NaCl
# and KCl and four laboratories' Na2SO4 brines at 323-423 K (GasBrineBench co2_part1). Split by
# file: a mechanism fitted on five sets is scored on the sixth.
# This variant sets the linear sulfate term (co2_sulfate_interaction) against the curved one
# (co2_sulfate_interaction_curved: + a1 (1/T - 1/298.15 K)) and the ternary one
# (co2_sulfate_interaction_ternary: zeta(CO2, Na+, SO4-2) refitted with a slope beside it);
# residuals.csv holds the named one's held-out predictions for every set (report.md's "Per data set").
# Run: reactdem diagnose inputs/diagnose/co2_solubility_sulfate_terms.yaml --out out/diagnose_sulfate_terms
study: diagnose
baseline: ../chem/co2_brines_pitzer.yaml
measured:
  - {file: ../data/measured/co2_solubility_nacl_hou2013.csv, kind: solubility, observables: [co2_molality]}
  - {file: ../data/measured/co2_solubility_nacl_chabab2019.csv, kind: solubility, observables: [co2_molality]}
  - {file: ../data/measured/co2_solubility_kcl_hou2013.csv, kind: solubility, observables: [co2_molality]}
  - {file: ../data/measured/co2_solubility_nacl_na2so4_dossantos2021.csv, kind: solubility, observables: [co2_molality]}
  - {file: ../data/measured/co2_solubility_323K_multilab.csv, kind: solubility, observables: [co2_molality]}
  - {file: ../data/measured/co2_solubility_na2so4_multilab.csv, kind: solubility, observables: [co2_molality]}
split: {method: leave_one_condition_out, by: [file]}
mechanisms: [co2_sulfate_interaction, co2_sulfate_interaction_curved, co2_sulfate_interaction_ternary]
