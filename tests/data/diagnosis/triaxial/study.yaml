# The triaxial diagnosis test study (tests/physics/test_diagnosis_triaxial.cpp): peak deviatoric
# stresses at four confining stresses, every other confining stress held out.
study: diagnose
baseline: baseline.yaml
measured:
  - {file: peaks.csv, kind: triaxial, observables: [peak_deviatoric_stress_Pa]}
split: {method: alternate, by: [confining_stress_Pa]}
fit: {seed: 1}    # triaxial defaults: scan 5, response_surface 2
plot: false
