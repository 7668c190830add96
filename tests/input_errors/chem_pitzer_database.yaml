# expect: chem_pitzer_database.yaml:5:13: chemistry.database
# expect: the Pitzer (or SIT) model, which reactdem does not implement yet
scenario: batch
chemistry:
  database: ../data/reference/phreeqc/databases/pitzer.dat
  components: [Na, Cl, C, Ca]
kinetics:
  minerals:
    - {phase: Calcite, area: 0.01 m2, rate: {preset: palandri_kharaka_calcite}}
