# expect: 3:12: container: the container overlaps the arrival rectangle
version: 1
container: {center: [0.45, 0.15]}
