# expect: 2:10: version: must lie in [1, 1], got 2
version: 2
