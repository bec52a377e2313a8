# Shorts laid flat, two legs, 0.54 x 0.5 m: front and back simulated as one sheet of two layers
# (docs/simulation.md "Garments": single-sheet simplification; seams are the outline).
# Pattern: shorts.obj, made by `clothbench garments make --out scenes/garments`.
name: shorts
pattern: shorts.obj           # relative to this file's folder
layers: 2                     # front + back: the sheet has 2 x mass and 2 x thickness
mass: 0.0595                  # kg per layer: 0.238 m^2 x 250 g/m^2 (cotton twill / chino,
                              # ~7-8 oz/yd^2 = 237-271 g/m^2; denim is 10-14 oz/yd^2 = 340-475)
stretch_stiffness: 1.0        # kLST of the triangle edges: woven twill barely stretches
bending_stiffness: 0.15       # kLST of the across-edge links: twill is stiffer than jersey
                              # (a guess, not calibrated)
damping: 0.01                 # Bullet kDP per step (as cotton.yaml)
thickness: 0.002              # m per layer: twill ~0.5-0.8 mm, plus seams and pockets
self_collision_distance: 0.009  # m, ~0.9 node spacing (used only with self-collision on)
friction_static: 0.6          # cotton on wood, 0.5-0.7 (as cotton.yaml)
friction_kinetic: 0.5
