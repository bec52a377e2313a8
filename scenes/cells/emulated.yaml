# The emulated cell (docs/hardware.md, "The emulated cell"): the whole hardware path against an
# emulated MotoROS controller and a camera double, with the simulation as the plant. Arms from
# the suite (urdf/clopema.urdf), the simulated stereo head's pairs served through libgphoto2's
# disk: driver.
backend: emulated
sensor: stereo-head
camera_framing: fixed
hardware:
  # the controller answers STOP_TRAJ_MODE once the simulation has run the trajectory, and a
  # gripper write once the simulated gripper has acted: allow for the simulation's wall time
  reply_timeout: 60
  grippers:   # the example wiring of the tests (the real cell's is in its own YAML)
    - {output: 10010, touch_input: 27010, actuation_time: 0.05}
    - {output: 10011, touch_input: 27011, actuation_time: 0.05}
