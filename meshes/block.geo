// A hexahedral block for the depostress FEM reference (depostress-fem --mesh FILE.msh).
// The top face is z = 0 (the loaded surface), the solid occupies -H <= z <= 0.
// Cells are graded toward the footprint: finer in the middle of x and y ("Bump") and toward the
// top ("Progression"), so the refinement that deal.II adds near every patch starts from small cells.
//
//   gmsh -3 meshes/block.geo -format msh22 -o block.msh \
//        -setnumber L 6.12 -setnumber H 0.5 -setnumber n 24 -setnumber nz 6
//
// Physical tags, read by deal.II's GridIn as boundary ids:
//   0 x-   1 x+   2 y-   3 y+   4 bottom (z = -H)   5 top (z = 0);  volume 1.
DefineConstant[
  L = {1.0, Name "block width (x and y) [m]"},
  H = {0.5, Name "block depth [m]"},
  cx = {0.0, Name "block centre x [m]"},
  cy = {0.0, Name "block centre y [m]"},
  n = {12, Name "cells per side in x and y"},
  nz = {6, Name "cells through the depth"},
  bump = {3.0, Name "middle/edge cell-size ratio in x, y (1: uniform)"},
  grading = {1.25, Name "growth of the cell depth from the top down (1: uniform)"}
];

x0 = cx - L / 2; x1 = cx + L / 2; y0 = cy - L / 2; y1 = cy + L / 2;
Point(1) = {x0, y0, -H}; Point(2) = {x1, y0, -H}; Point(3) = {x1, y1, -H}; Point(4) = {x0, y1, -H};
Point(5) = {x0, y0, 0};  Point(6) = {x1, y0, 0};  Point(7) = {x1, y1, 0};  Point(8) = {x0, y1, 0};

Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {4, 3}; Line(4) = {1, 4};   // bottom edges
Line(5) = {5, 6}; Line(6) = {6, 7}; Line(7) = {8, 7}; Line(8) = {5, 8};   // top edges
Line(9) = {5, 1}; Line(10) = {6, 2}; Line(11) = {7, 3}; Line(12) = {8, 4}; // vertical edges, top to bottom

Transfinite Curve{1, 2, 3, 4, 5, 6, 7, 8} = n + 1 Using Bump bump;
Transfinite Curve{9, 10, 11, 12} = nz + 1 Using Progression grading;

Curve Loop(1) = {8, 12, -4, -9};   Plane Surface(1) = {1};  // x-
Curve Loop(2) = {6, 11, -2, -10};  Plane Surface(2) = {2};  // x+
Curve Loop(3) = {5, 10, -1, -9};   Plane Surface(3) = {3};  // y-
Curve Loop(4) = {7, 11, -3, -12};  Plane Surface(4) = {4};  // y+
Curve Loop(5) = {1, 2, -3, -4};    Plane Surface(5) = {5};  // bottom
Curve Loop(6) = {5, 6, -7, -8};    Plane Surface(6) = {6};  // top

Transfinite Surface{1:6};
Recombine Surface{1:6};
Surface Loop(1) = {1:6};
Volume(1) = {1};
Transfinite Volume{1} = {1, 2, 3, 4, 5, 6, 7, 8};
Recombine Volume{1};

Physical Surface(0) = {1};
Physical Surface(1) = {2};
Physical Surface(2) = {3};
Physical Surface(3) = {4};
Physical Surface(4) = {5};
Physical Surface(5) = {6};
Physical Volume(1) = {1};
