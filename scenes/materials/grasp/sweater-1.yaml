# Grasping benchmark item sweater-1: wool knit (thesis 4.6.1, Table 4.1: 5 categories x 3 items).
# One rectangular layer standing for the garment (item 1 of 3: size and stiffness variants).
# Mass: 280 g/m^2 x 0.44 x 0.36 m = 44.4 g; knitted wool jumper fabric is 250-400 g/m^2.
# Stiffness (Bullet kLST, relative to ../cotton.yaml: stretch 1.0, shear 0.6, bending 0.08):
# a loose knit: the most stretch and shear, bends easily; thick (4-5 mm).
# Nodes: ~1 cm spacing (1.00 x 1.00 cm); flat size fits the
# default camera's view (|x| < 0.58, |y| < 0.43 m).
name: sweater-1
size_x: 0.44                   # m
size_y: 0.36                   # m
nodes_x: 45
nodes_y: 37
mass: 0.0444                 # kg
stretch_stiffness: 0.60       # kLST structural links
shear_stiffness: 0.30         # kLST diagonals
bending_stiffness: 0.030       # kLST distance-2 links
damping: 0.01                 # Bullet kDP per step (as cotton.yaml)
thickness: 0.004              # m; table contact margin = thickness / 2
self_collision_distance: 0.0085  # m, ~0.85 node spacing
friction_static: 0.7          # fabric on wood
friction_kinetic: 0.6
