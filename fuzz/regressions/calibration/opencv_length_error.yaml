%YAML:1.0
---
# Midd응응응응응응응응응응응응응응응응응응응응응응응응�0, 0, 0, 0, 0 ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 8.0, 0.0, 4.0, 0.0, 8.0, 4.0, 0.0, 0.0, 1.0 ]
D2: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0, 0, 0, 0, 0 ]
R: !!opencv-matrix
   ro cols: 5
   dt: d
   data: [ 0, 0, 0, 0, 0 ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 8.0, 0.0, 4.0, 0.0, 8.0, 4.0, 0.0, 0.0, 1.0 ]
D2: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   : !!opencv-matrix
   rows: 3
   cols: 4
   dt: d
   data: [ 1870., 0., 320., 0., 0., 1870., 277., 0., 0., 0., 1., 0. ]
P2: !!opencv-matrix
   rows:  dt: d
   data: [ 0, 0, 0, 0, 0 ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 8.0, 0.0, 8.0, 4.0, 0.0, 0.0, 1.0 ]
D2: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0, 0, 0, 0., 1870., 0., 0., 6.25, 0. ]
