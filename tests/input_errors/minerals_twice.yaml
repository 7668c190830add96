# expect: dem.minerals
# expect: 'quartz' is listed twice
dem:
  minerals: [quartz, calcite, quartz]
