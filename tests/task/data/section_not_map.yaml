# expect: 3:8: table: expected a map
version: 1
table: big
