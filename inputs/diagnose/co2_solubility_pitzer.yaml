# Diagnose the CO2 solubility of the Pitzer model (PHREEQC's pitzer.dat, inputs/chem/
# batch_calcite_pitzer.yaml) against both measured sets in NaCl brines: Hou, Maitland & Trusler
# (2013, J. Supercrit. Fluids 78:78, Table 2) and Chabab et al. (2019, Int. J. Greenh. Gas Control
# 91:102825, Table 2); inputs/data/measured/README.md. Fitted on one set, scored on the other.
# Run: reactdem diagnose inputs/diagnose/co2_solubility_pitzer.yaml --out out/diagnose_pitzer
study: diagnose
baseline: ../chem/batch_calcite_pitzer.yaml   # its chemistry and brine sections; conditions from the data
measured:
  - {file: ../data/measured/co2_solubility_nacl_hou2013.csv, kind: solubility, observables: [co2_molality]}
  - {file: ../data/measured/co2_solubility_nacl_chabab2019.csv, kind: solubility, observables: [co2_molality]}
split: {method: leave_one_condition_out, by: [file]}
