# expect: parallel_min_items_negative.yaml:4:34: dem.neighbor.parallel_min_items
# expect: expected an integer between 0 and 1000000000, found -3
dem:
  neighbor: {parallel_min_items: -3}
