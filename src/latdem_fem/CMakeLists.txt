# The FEM reference of the paper: linear triangles on the lattice's nodes,
# plugged into the engine's integrator through latdem::InternalForces.
add_library(latdem_fem
  linear_triangle.cpp
  fem_model.cpp
)
add_library(latdem::fem ALIAS latdem_fem)
target_include_directories(latdem_fem PUBLIC ${PROJECT_SOURCE_DIR}/src)
# The same bits on every ISA, as the engine promises (src/latdem/CMakeLists.txt):
# no fused multiply-adds, whose forming depends on -march, and none of
# Eigen's packet paths, whose sums round otherwise than its scalar ones.
target_compile_options(latdem_fem PRIVATE ${LATDEM_WARNINGS} -ffp-contract=off)
target_compile_definitions(latdem_fem PRIVATE EIGEN_DONT_VECTORIZE)
target_link_libraries(latdem_fem PUBLIC latdem Eigen3::Eigen)
