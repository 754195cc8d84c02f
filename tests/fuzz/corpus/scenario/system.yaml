version: 1
system:
  run: {time_limit: 100000}
  recognizer: {}
