// A .geo file with a syntax error: read_gmsh_mesh reports Gmsh's parse error.
Point(1) = {0, 0, 0, 0.1};
Point(2) = {1, 0, 0 0.1};
