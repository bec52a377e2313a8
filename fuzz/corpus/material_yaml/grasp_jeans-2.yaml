# Grasping benchmark item jeans-2: denim (cotton twill) (thesis 4.6.1, Table 4.1: 5 categories x
#   3 items).
# One rectangular layer standing for the garment (item 2 of 3: size and stiffness variants).
# Mass: 440 g/m^2 x 0.56 x 0.40 m = 98.6 g; denim is specified in oz/yd^2: 12-14 oz = 407-475
#   g/m^2 (1 oz/yd^2 = 33.9 g/m^2).
# Stiffness (Bullet kLST, relative to ../cotton.yaml: stretch 1.0, shear 0.6, bending 0.08):
# a heavy twill: no stretch, stiff shear, the stiffest bending (thesis 4.6.1: jeans the
#   stiffest, hardest to grasp).
# Nodes: ~1 cm spacing (1.00 x 1.00 cm); flat size fits the
# default camera's view (|x| < 0.58, |y| < 0.43 m).
name: jeans-2
size_x: 0.56                   # m
size_y: 0.40                   # m
nodes_x: 57
nodes_y: 41
mass: 0.0986                 # kg
stretch_stiffness: 1.00       # kLST structural links
shear_stiffness: 0.80         # kLST diagonals
bending_stiffness: 0.260       # kLST distance-2 links
damping: 0.01                 # Bullet kDP per step (as cotton.yaml)
thickness: 0.004              # m; table contact margin = thickness / 2
self_collision_distance: 0.0085  # m, ~0.85 node spacing
friction_static: 0.6          # fabric on wood
friction_kinetic: 0.5
