// The single-edge-notched beam of cases/notched-beam-3pb.toml as a Gmsh
// geometry: 400 x 100 mm, a 2 mm notch from the bottom to half the depth at
// mid-span. The supports and the load point are geometry points, so a node
// lies exactly on each, named by physical groups that the case file uses as
// node sets. Metres. latdem meshes it with first-order triangles
// (lattice.kind = "mesh", lattice.file = "meshes/notched-beam.geo").
h = 0.0025;   // element size, m

Point(1) = {0.0, 0.0, 0, h};
Point(2) = {0.02, 0.0, 0, h};     // left support
Point(3) = {0.199, 0.0, 0, h};
Point(4) = {0.199, 0.05, 0, h};   // notch tip, left corner
Point(5) = {0.201, 0.05, 0, h};   // notch tip, right corner
Point(6) = {0.201, 0.0, 0, h};
Point(7) = {0.38, 0.0, 0, h};     // right support
Point(8) = {0.4, 0.0, 0, h};
Point(9) = {0.4, 0.1, 0, h};
Point(10) = {0.2, 0.1, 0, h};     // load point
Point(11) = {0.0, 0.1, 0, h};

Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 5};
Line(5) = {5, 6};
Line(6) = {6, 7};
Line(7) = {7, 8};
Line(8) = {8, 9};
Line(9) = {9, 10};
Line(10) = {10, 11};
Line(11) = {11, 1};

Curve Loop(1) = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
Plane Surface(1) = {1};

Physical Point("left_support") = {2};
Physical Point("right_support") = {7};
Physical Point("load_point") = {10};
Physical Curve("notch_flanks") = {3, 4, 5};
Physical Curve("top_edge") = {9, 10};
Physical Surface("beam") = {1};
