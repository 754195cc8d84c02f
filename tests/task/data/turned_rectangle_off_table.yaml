# expect: arrival_rectangle: the arrival rectangle lies (partly) off the table
version: 1
arrival_rectangle: {center: [0.72, 0.05], yaw: 0.8}
