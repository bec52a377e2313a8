# Square towel of the dual-arm benchmarks (thesis 4.6.2: "a square towel is randomly wrinkled").
# Same fabric constants as cotton.yaml (docs/simulation.md explains each value's origin), square.
name: towel
size_x: 0.45                  # m: square, about the cotton cloth's area (0.2 m^2)
size_y: 0.45                  # m
nodes_x: 48                   # 9.6 mm spacing, as cotton's 9.4 mm
nodes_y: 48
mass: 0.081                   # kg: 0.2025 m^2 at 400 g/m^2 (a cotton towel)
stretch_stiffness: 1.0        # Bullet kLST of structural links, [0, 1]
shear_stiffness: 0.6          # kLST of the two diagonals per cell
bending_stiffness: 0.08       # kLST of distance-2 links: low, the towel folds easily
damping: 0.01                 # Bullet kDP per step
thickness: 0.003              # m; table contact margin = thickness / 2
self_collision_distance: 0.008  # m, ~0.85 node spacing
friction_static: 0.6          # cotton on wood, 0.5-0.7
friction_kinetic: 0.5         # Bullet kDF
