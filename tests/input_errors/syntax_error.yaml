# expect: syntax_error.yaml:
# expect: YAML syntax error
dem:
  bond: {lambda: 0.5
sample:
