# Grasping benchmark item jacket-1: jacket shell (cotton canvas/twill, lined) (thesis 4.6.1,
#   Table 4.1: 5 categories x 3 items).
# One rectangular layer standing for the garment (item 1 of 3: size and stiffness variants).
# Mass: 300 g/m^2 x 0.48 x 0.40 m = 57.6 g; cotton canvas/twill jacket fabric is 270-400 g/m^2.
# Stiffness (Bullet kLST, relative to ../cotton.yaml: stretch 1.0, shear 0.6, bending 0.08):
# woven and stiff, between shirt and denim in bending; thick (5-6 mm with the lining).
# Nodes: ~1 cm spacing (1.00 x 1.00 cm); flat size fits the
# default camera's view (|x| < 0.58, |y| < 0.43 m).
name: jacket-1
size_x: 0.48                   # m
size_y: 0.40                   # m
nodes_x: 49
nodes_y: 41
mass: 0.0576                 # kg
stretch_stiffness: 1.00       # kLST structural links
shear_stiffness: 0.70         # kLST diagonals
bending_stiffness: 0.150       # kLST distance-2 links
damping: 0.01                 # Bullet kDP per step (as cotton.yaml)
thickness: 0.005              # m; table contact margin = thickness / 2
self_collision_distance: 0.0085  # m, ~0.85 node spacing
friction_static: 0.5          # fabric on wood
friction_kinetic: 0.4
