# expect: scenario: expected one of compression, triaxial, found 'triaxal' (did you mean 'triaxial'?)
scenario: triaxal
