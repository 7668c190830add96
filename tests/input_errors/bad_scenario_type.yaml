# expect: scenario: expected one of compression, triaxial, batch, found 'triaxal' (did you mean 'triaxial'?)
scenario: triaxal
