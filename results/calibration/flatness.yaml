%YAML:1.0
---
# clothbench flatness calibration (thesis 3.7.2): 100 % at *_flat, 0 % at *_worst.
# global: mean window entropy of normal (inclination, azimuth) histograms [nats];
# local: ln(Eq. 4.6 volume [mm^3]) of the largest geometry wrinkle; flat_area [m^2].
global_flat: 0.
global_worst: 3.2457084357072485e+00
local_flat: 5.9914645471079817e+00
local_worst: 1.0948696299223105e+01
flat_area: 2.0029619000033122e-01
provisional: 0
source: "clothbench calibrate flatness: material \'cotton\', flat cloth, then 20 successive random grasp-lift-drops (sim::Crumple, one drop each, lifts of 0.08-0.20 m, seeds 1..20); worst = max over the drops; local = ln(Eq. 4.6 volume [mm^3]) of the geometry parser\'s largest wrinkle, 100 % at ln(its smallest admitted volume)"
