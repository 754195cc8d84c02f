# expect: YAML syntax error
version: 1
table: {center: [0.3, 0.0
