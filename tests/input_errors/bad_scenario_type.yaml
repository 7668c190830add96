# expect: scenario: expected one of compression, triaxial, batch, transport, alteration, found 'triaxal' (did you mean 'triaxial'?)
scenario: triaxal
