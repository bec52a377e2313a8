# Default cloth of the flattening benchmark (docs/simulation.md explains each value's origin).
name: cotton
size_x: 0.5                   # m (issue: about 0.5 x 0.4 m)
size_y: 0.4                   # m
nodes_x: 54                   # thesis Fig. 3.3: 54 x 45 particles
nodes_y: 45
mass: 0.08                    # kg: 0.2 m^2 at ~400 g/m^2 (a cotton towel)
stretch_stiffness: 1.0        # Bullet kLST of structural links, [0, 1]
shear_stiffness: 0.6          # kLST of the two diagonals per cell
bending_stiffness: 0.08       # kLST of distance-2 links: low, the cloth folds easily
damping: 0.01                 # Bullet kDP per step
thickness: 0.003              # m; table contact margin = thickness / 2
self_collision_distance: 0.008  # m, ~0.85 node spacing
friction_static: 0.6          # cotton on wood, 0.5-0.7
friction_kinetic: 0.5         # Bullet kDF
