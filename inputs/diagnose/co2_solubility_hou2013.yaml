# Diagnose reactdem's CO2 solubility (the builtin phreeqc.dat subset: Peng-Robinson gas, the
# pressure-corrected log K of CO2(g), CO2(aq) activity by the database's model) against the
# solubilities in 2.5 and 4.0 mol/kg NaCl brines measured by Hou, Maitland & Trusler (2013,
# J. Supercrit. Fluids 78:78, Table 2; inputs/data/measured/README.md). The fit sees one salinity
# and is scored on the other (leave one nacl_molal out).
# Run: reactdem diagnose inputs/diagnose/co2_solubility_hou2013.yaml --out out/diagnose_hou2013
study: diagnose
baseline: ../chem/batch_calcite.yaml      # its chemistry and brine sections; conditions from the data
measured:
  - {file: ../data/measured/co2_solubility_nacl_hou2013.csv, kind: solubility, observables: [co2_molality]}
split: {method: leave_one_condition_out, by: [nacl_molal]}
