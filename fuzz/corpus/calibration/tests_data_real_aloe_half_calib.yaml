%YAML:1.0
---
# Middlebury 2006 "Aloe" pair (as shipped by Debian's opencv-doc) at half size, 641x555: the images are
# rectified already, so R = R1 = R2 = I and P1/P2 are the intrinsics. Focal length 3740 px at full size
# (1870 px here), baseline 160 mm (Middlebury 2006 dataset description). The principal point is taken at
# the image centre; disparity scoring does not depend on it, nor on the dataset's disparity offset.
image_width: 641
image_height: 555
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1870., 0., 320., 0., 1870., 277., 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1870., 0., 320., 0., 1870., 277., 0., 0., 1. ]
D2: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -0.16, 0., 0. ]
R1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
R2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
P1: !!opencv-matrix
   rows: 3
   cols: 4
   dt: d
   data: [ 1870., 0., 320., 0., 0., 1870., 277., 0., 0., 0., 1., 0. ]
P2: !!opencv-matrix
   rows: 3
   cols: 4
   dt: d
   data: [ 1870., 0., 320., -299.2, 0., 1870., 277., 0., 0., 0., 1., 0. ]
Q: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 1., 0., 0., -320., 0., 1., 0., -277., 0., 0., 0., 1870., 0., 0., 6.25, 0. ]
