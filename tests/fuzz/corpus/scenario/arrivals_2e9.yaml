version: 1
arrivals: {mode: random, count: 2000000000}
