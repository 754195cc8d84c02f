version: 1
cameras: [{name: big, width: 60000, height: 60000, pose: {xyz: [0, 0, 1]}}]
