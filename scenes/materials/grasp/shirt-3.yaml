# Grasping benchmark item shirt-3: jaconet (light plain-woven cotton) (thesis 4.6.1, Table 4.1:
#   5 categories x 3 items).
# One rectangular layer standing for the garment (item 3 of 3: size and stiffness variants).
# Mass: 120 g/m^2 x 0.58 x 0.44 m = 30.6 g; jaconet / cotton shirting is 80-130 g/m^2.
# Stiffness (Bullet kLST, relative to ../cotton.yaml: stretch 1.0, shear 0.6, bending 0.08):
# woven: barely stretches (as cotton.yaml); thin but a dense weave bends stiffer than a knit
#   (thesis 4.6.1: shirts among the stiff, hard-to-grasp items).
# Nodes: ~1 cm spacing (1.00 x 1.00 cm); flat size fits the
# default camera's view (|x| < 0.58, |y| < 0.43 m).
name: shirt-3
size_x: 0.58                   # m
size_y: 0.44                   # m
nodes_x: 59
nodes_y: 45
mass: 0.0306                 # kg
stretch_stiffness: 1.00       # kLST structural links
shear_stiffness: 0.65         # kLST diagonals
bending_stiffness: 0.140       # kLST distance-2 links
damping: 0.01                 # Bullet kDP per step (as cotton.yaml)
thickness: 0.002              # m; table contact margin = thickness / 2
self_collision_distance: 0.0085  # m, ~0.85 node spacing
friction_static: 0.5          # fabric on wood
friction_kinetic: 0.4
