# expect: sample.porosity: unknown key; the keys allowed here are: file, bonds
sample:
  file: ../cli/test_cli.sh
  porosity: 0.4
