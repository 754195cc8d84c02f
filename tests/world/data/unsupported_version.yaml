# expect: 2:10: version: unsupported version 2 (this program reads version 1)
version: 2
