# The simulated CloPeMa stereo head as the cell's depth sensor (docs/sensors.md "The stereo
# head"): the head's centre at the default overhead camera (1 m above the table), frames in the
# left camera. Every stereo_head field is optional; these are a quarter-size head with mild
# barrel distortion.
backend: sim
sensor: stereo-head
stereo_head:
  preset: scaled            # the CloPeMa head (4928 x 3264, f 6000 px) scaled; clopema = full size
  resolution: [480, 318]    # [px] scaled to 480 wide (focal follows)
  baseline: 0.2             # [m]
  vergence_deg: 11.42       # optical axes crossing 1 m in front of the head
  distortion: [-0.05, 0.01] # radial k1, k2 of both lenses
  texture_seed: 3           # the procedural cloth and table texture
  depth_range: [0.6, 1.4]   # [m] z searched by the matcher
