# expect: 4:1: colour_scheme: unknown key
version: 1
name: broken
colour_scheme: dark
