// Curves and no surface: meshing in 2D gives no triangles.
Point(1) = {0, 0, 0, 0.1}; Point(2) = {1, 0, 0, 0.1}; Point(3) = {1, 1, 0, 0.1};
Line(1) = {1, 2}; Line(2) = {2, 3};
