# Square terry towel, 0.5 x 0.5 m, one layer (docs/simulation.md "Garments").
# Pattern: towel.obj, made by `clothbench garments make --out scenes/garments` (~1 cm spacing).
name: towel
pattern: pattern.obj            # relative to this file's folder
layers: 1                     # a towel is one sheet of fabric
mass: 0.1                     # kg per layer: 0.25 m^2 x 400 g/m^2 (terry hand towels 360-450
                              # g/m^2, mrmutlu.com "Choosing the right GSM"; light towels
                              # 300-400, medium 400-600 g/m^2, askvity.info towel grading)
stretch_stiffness: 1.0        # Bullet kLST of the triangle edges; woven terry barely stretches
bending_stiffness: 0.12       # kLST of the across-edge links: thick pile, stiffer than cotton
                              # sheet (0.08); a guess, not calibrated
damping: 0.01                 # Bullet kDP per step (as cotton.yaml)
thickness: 0.004              # m per layer: terry pile ~3-5 mm; contact at thickness / 2
self_collision_distance: 0.009  # m, ~0.9 node spacing (used only with self-collision on)
friction_static: 0.6          # cotton on wood, 0.5-0.7 (as cotton.yaml)
friction_kinetic: 0.5
