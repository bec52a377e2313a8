%YAML:1.0
---
# clothbench flatness calibration (thesis 3.7.2): 100 % at *_flat, 0 % at *_worst.
# global: mean window entropy of normal (inclination, azimuth) histograms [nats];
# local: ln(length_mm x height_mm) of the largest wrinkle; flat_area [m^2] for coverage.
global_flat: 0.
global_worst: 1.2502143851223220e+00
local_flat: 4.6051701859880918e+00
local_worst: 9.0021439997112829e+00
flat_area: 2.0029619000033122e-01
provisional: 0
source: "clothbench calibrate flatness: material \'cotton\', flat cloth, then 20 successive random grasp-lift-drops (sim::Crumple, one drop each, seeds 1..20); worst = max over the drops, local over both methods"
