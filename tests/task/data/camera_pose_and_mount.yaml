# expect: 4:5: cameras[0]: give exactly one of 'pose' (fixed in the world) or 'mount' (on a robot link)
version: 1
cameras:
  - name: wrist
    pose: {xyz: [0, 0, 1], rpy: [0, 0, 0]}
    mount: {link: camera_link}
