# The simulated cell with the stereo head and no simulator mask: the emulated cell's twin
# without the hardware path (docs/hardware.md, "The emulated cell", results/hardware/).
backend: sim
sensor: stereo-head
camera_framing: fixed
sim:
  mask: false
