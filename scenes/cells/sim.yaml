# The simulated cell as the suites use it (docs/formats.md, "Cell YAML"). Pass a copy with
# --cell to change the backend's options; fields left out keep each suite's defaults.
backend: sim
# urdf: ../../urdf/clopema.urdf   # the arms (the grasp and dual-arm suites set it themselves)
# camera: my_camera.yaml          # an OpenCV camera YAML (K, D, width, height, world_T_camera)
render_rgb: false                 # perception reads depth and mask only
sim:
  freeze_speed: 0.001             # [m/s] resting cloth not stepped while arms move in free space
