# expect: chem_pitzer_without_block.yaml:6:19: chemistry.activity_model
# expect: activity model pitzer needs a database with a PITZER block (pitzer.dat)
scenario: batch
chemistry:
  database: ../data/reference/phreeqc/databases/phreeqc.dat
  activity_model: pitzer
  components: [Na, Cl, C, Ca]
kinetics:
  minerals:
    - {phase: Calcite, area: 0.01 m2, rate: {preset: palandri_kharaka_calcite}}
