%YAML:1.0
---
image_width: 8
image_height: 8
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 8.0, 0.0, 4.0, 0.0, 8.0, 4.0, 0.0, 0.0, 1.0 ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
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
   data: [ 0, 0, 0, 0, 0 ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1, 0, 0, 0, 1, 0, 0, 0, 1 ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ .Nan, 0., 0. ]
