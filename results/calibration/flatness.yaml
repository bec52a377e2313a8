%YAML:1.0
---
# clothbench flatness calibration (thesis 3.7.2): 100 % at *_flat, 0 % at *_worst.
# PROVISIONAL (see docs/perception.md, "Flatness calibration"): placeholder being measured.
global_flat: 0.
global_worst: 1.08
local_flat: 4.6051701859880918
local_worst: 10.572597051473935
flat_area: 0.29999999999999999
provisional: 1
source: "provisional"
