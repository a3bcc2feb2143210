# The FEM reference of the paper: linear triangles on the lattice's nodes,
# plugged into the engine's integrator through latdem::InternalForces.
add_library(latdem_fem
  linear_triangle.cpp
  fem_model.cpp
)
add_library(latdem::fem ALIAS latdem_fem)
target_include_directories(latdem_fem PUBLIC ${PROJECT_SOURCE_DIR}/src)
# The same bits on every ISA, as the engine promises (src/latdem/CMakeLists.txt):
# no fused multiply-adds, whose forming depends on -march (Eigen's scalar
# path is the whole build's, CMakeLists.txt).
target_compile_options(latdem_fem PRIVATE ${LATDEM_WARNINGS} -ffp-contract=off)
target_link_libraries(latdem_fem PUBLIC latdem Eigen3::Eigen)
