# expect: sample.pore_filling_mineral
# expect: calcite
dem:
  minerals: [quartz, siderite]
  bond: {cement: siderite}
sample:
  pore_filling_mineral: calcite
