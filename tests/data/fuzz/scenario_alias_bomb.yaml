scenario: triaxial
a: &a [1, 2, 3, 4, 5, 6, 7, 8]
b: &b [*a, *a, *a, *a, *a, *a, *a, *a]
c: &c [*b, *b, *b, *b, *b, *b, *b, *b]
dem: {density: 2650 kg/m3}
