# The triaxial diagnosis benchmark (issue 10: a triaxial diagnosis of a 500-grain sample in < 10
# min on 2 cores): peak deviatoric stresses of the 500-grain triaxial_small example at four
# confining stresses, every other one held out, the three mechanics mechanisms, triaxial fit
# defaults. bench/run_diagnosis_bench.sh --triaxial synthesizes the data (friction hidden).
study: diagnose
baseline: ../../../inputs/examples/triaxial_small.yaml
measured:
  - {file: peaks.csv, kind: triaxial, observables: [peak_deviatoric_stress_Pa]}
split: {method: alternate, by: [confining_stress_Pa]}
plot: false
