# expect: scenario: expected one of compression, triaxial, batch, transport, found 'triaxal' (did you mean 'triaxial'?)
scenario: triaxal
