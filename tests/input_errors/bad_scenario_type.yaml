# expect: scenario: expected one of compression, found 'triaxal'
scenario: triaxal
