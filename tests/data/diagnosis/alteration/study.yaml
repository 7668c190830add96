# The alteration diagnosis test study (tests/physics/test_diagnosis_alteration.cpp): the axial
# strain (compaction) history of the baseline box at 15 times, even rows training the fit that
# predicts the odd ones and back.
study: diagnose
baseline: baseline.yaml
measured:
  - {file: history.csv, kind: alteration, observables: [axial_strain]}
fit: {seed: 1}    # alteration defaults: scan 11, response_surface 3
