version: 1
physics: {dt: 1.0e-12}
