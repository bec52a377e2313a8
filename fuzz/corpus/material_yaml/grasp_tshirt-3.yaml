# Grasping benchmark item tshirt-3: fine cotton single jersey (knit) (thesis 4.6.1, Table 4.1: 5
#   categories x 3 items).
# One rectangular layer standing for the garment (item 3 of 3: size and stiffness variants).
# Mass: 180 g/m^2 x 0.56 x 0.44 m = 44.4 g; single jersey t-shirt fabric is sold at 140-200
#   g/m^2 (fine jersey 140-160).
# Stiffness (Bullet kLST, relative to ../cotton.yaml: stretch 1.0, shear 0.6, bending 0.08):
# a knit: stretches and shears more than woven cotton, bends very easily (lower than
#   cotton.yaml's 0.08).
# Nodes: ~1 cm spacing (1.00 x 1.00 cm); flat size fits the
# default camera's view (|x| < 0.58, |y| < 0.43 m).
name: tshirt-3
size_x: 0.56                   # m
size_y: 0.44                   # m
nodes_x: 57
nodes_y: 45
mass: 0.0444                 # kg
stretch_stiffness: 0.85       # kLST structural links
shear_stiffness: 0.45         # kLST diagonals
bending_stiffness: 0.050       # kLST distance-2 links
damping: 0.01                 # Bullet kDP per step (as cotton.yaml)
thickness: 0.0025              # m; table contact margin = thickness / 2
self_collision_distance: 0.0085  # m, ~0.85 node spacing
friction_static: 0.6          # fabric on wood
friction_kinetic: 0.5
