# expect: bad_choice.yaml:5:10: dem.contact.law
# expect: expected one of linear, hertz_mindlin, found 'hertz' (did you mean
dem:
  contact:
    law: hertz
