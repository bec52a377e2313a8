%YAML:1.0
---
width: 640
height: 480
K: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.5425625842204079e+02, 0., 3.1950000000000000e+02, 0.,
       5.5425625842204079e+02, 2.3950000000000000e+02, 0., 0., 1. ]
D: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
world_T_camera: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 1., 0., 0., 0., 0., -1., 0., 0., 0., 0., -1., 1., 0., 0., 0.,
       1. ]
