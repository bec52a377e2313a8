# T-shirt laid flat, 0.7 x 0.6 m: front and back simulated as one sheet of two layers
# (docs/simulation.md "Garments": single-sheet simplification; seams are the outline).
# Pattern: tshirt.obj, made by `clothbench garments make --out scenes/garments`.
name: tshirt
pattern: pattern.obj           # relative to this file's folder
layers: 2                     # front + back: the sheet has 2 x mass and 2 x thickness
mass: 0.0487                  # kg per layer: 0.3043 m^2 x 160 g/m^2 (single jersey: 130-160
                              # lightweight, 160-200 g/m^2 standard t-shirts, dongyuetextile.com
                              # "single jersey fabric"; a standard tee 5.5 oz/yd^2 = 186 g/m^2,
                              # printwearmag.com "weight per ounce")
stretch_stiffness: 1.0        # kLST of the triangle edges. Jersey stretches more than woven
                              # cotton, but softer links settle slower (0.9: a drop settled in
                              # 2.4 s instead of 1.6 s, probe): kept at 1.0 as the others
bending_stiffness: 0.04       # kLST of the across-edge links: thin jersey drapes (a guess)
damping: 0.01                 # Bullet kDP per step (as cotton.yaml)
thickness: 0.0015             # m per layer: single jersey ~0.5-1 mm, loose when laid flat
self_collision_distance: 0.009  # m, ~0.9 node spacing (used only with self-collision on)
friction_static: 0.6          # cotton on wood, 0.5-0.7 (as cotton.yaml)
friction_kinetic: 0.5
