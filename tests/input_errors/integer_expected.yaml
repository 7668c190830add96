# expect: integer_expected.yaml:3:7: seed: expected an integer, found 'abc'
scenario: compression
seed: abc
