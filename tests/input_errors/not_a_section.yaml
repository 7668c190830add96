# expect: not_a_section.yaml:3:6: dem: expected a section (a map of keys), found '5'
scenario: compression
dem: 5
