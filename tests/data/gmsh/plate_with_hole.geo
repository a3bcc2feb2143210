// A 1 m x 0.5 m plate with a circular hole of radius 0.1 m at (0.5, 0.25),
// first-order triangles of about 0.1 m (0.04 m around the hole).
// Fixture of tests/unit/io/test_gmsh_mesh.cpp; the .msh files beside it are
// this file meshed by gmsh 4.8.4 (see README.md).
h = 0.1;
hc = 0.04;
Point(1) = {0, 0, 0, h};
Point(2) = {1, 0, 0, h};
Point(3) = {1, 0.5, 0, h};
Point(4) = {0, 0.5, 0, h};
Point(5) = {0.5, 0.25, 0, hc};
Point(6) = {0.6, 0.25, 0, hc};
Point(7) = {0.5, 0.35, 0, hc};
Point(8) = {0.4, 0.25, 0, hc};
Point(9) = {0.5, 0.15, 0, hc};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Circle(5) = {6, 5, 7};
Circle(6) = {7, 5, 8};
Circle(7) = {8, 5, 9};
Circle(8) = {9, 5, 6};
Curve Loop(1) = {1, 2, 3, 4};
Curve Loop(2) = {5, 6, 7, 8};
Plane Surface(1) = {1, 2};
Physical Curve("bottom") = {1};
Physical Curve("right") = {2};
Physical Curve("top") = {3};
Physical Curve("left") = {4};
Physical Curve("hole") = {5, 6, 7, 8};
Physical Curve(20) = {1, 2};  // unnamed: "1:20"
Physical Point("origin") = {1};
Physical Point("centre") = {5};  // the hole's centre: a geometry point no triangle uses
Physical Surface("plate") = {1};
Physical Surface("steel") = {1};  // a second group of the same surface: a .msh v2 file writes its triangles twice
Mesh.ElementOrder = 1;
