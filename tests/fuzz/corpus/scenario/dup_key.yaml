version: 1
name: a
name: b
