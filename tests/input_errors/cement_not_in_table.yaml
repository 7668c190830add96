# expect: dem.bond.cement
# expect: siderit
# expect: did you mean 'siderite'
dem:
  minerals: [quartz, siderite]
  bond: {cement: siderit}
