# The alteration diagnosis test study of the dissolving grains (baseline_grains.yaml): the axial
# strain (compaction) history of the baseline box at 12 times to 24 s, even rows training the fit that
# predicts the odd ones and back.
study: diagnose
baseline: baseline_grains.yaml
measured:
  - {file: history_grains.csv, kind: alteration, observables: [axial_strain]}
fit: {seed: 1}    # alteration defaults: scan 11, response_surface 3
