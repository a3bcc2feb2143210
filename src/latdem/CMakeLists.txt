# The engine: lattice, material, springs, DEM time stepping. No file I/O.
add_library(latdem
  core/portable_trig.cpp
  lattice/hex_lattice.cpp
  lattice/hex_plate.cpp
  lattice/clipped_hex_lattice.cpp
  lattice/triangulation.cpp
  lattice/node_set.cpp
  lattice/lattice_defects.cpp
  material/material.cpp
  material/wave_speeds.cpp
  springs/spring_stiffness.cpp
  springs/spring_model.cpp
  springs/triangle_springs.cpp
  dem/lattice_model.cpp
  dem/spring_forces.cpp
  dem/area_forces.cpp
  dem/coupling_forces.cpp
  dem/triangle_stress.cpp
  dem/band_schedule.cpp
  dem/model_window.cpp
  dem/spring_runs.cpp
  dem/indexed_springs.cpp
  dem/lattice_forces.cpp
  dem/stability.cpp
  dem/top_frequency.cpp
  dem/time_function.cpp
  dem/rigid_wall.cpp
  dem/nodal_load.cpp
  dem/velocity_verlet.cpp
  dem/kinetic_energy.cpp
  dem/simulation.cpp
  dem/simulation_sweep.cpp
  dem/serial_domain.cpp
  dem/boundary.cpp
  dem/rupture_record.cpp
  dem/triangle_damage.cpp
  dem/triangle_elements.cpp
  dem/element_damage.cpp
  dem/saw_tooth_damage.cpp
  dem/damaged_triangle_forces.cpp
  dem/force_layout.cpp
  dem/sparse_cholesky.cpp
  dem/supernodal_kernels.cpp
  dem/linear_statics.cpp
  dem/static_equilibrium.cpp
  core/counter_rng.cpp
  core/exact_sum.cpp
  fracture/spring_strength.cpp
  fracture/fracture_energy.cpp
  fracture/saw_tooth.cpp
  fracture/crack_tracker.cpp
  fracture/crack_neighbourhood.cpp
  fracture/crack_front.cpp
)
add_library(latdem::latdem ALIAS latdem)
target_include_directories(latdem PUBLIC ${PROJECT_SOURCE_DIR}/src)
# No fused multiply-adds anywhere in the engine: whether the compiler forms
# them depends on -march, and the engine promises the same bits for the same
# case: from the strength generator on every machine, from the AVX-512, AVX2
# and baseline versions of the vector passes, and from the fused step and the
# step by passes (which repeat each other's arithmetic in different files).
target_compile_options(latdem PRIVATE ${LATDEM_WARNINGS} -ffp-contract=off)
target_link_libraries(latdem PUBLIC fmt::fmt Eigen3::Eigen OpenMP::OpenMP_CXX)

# The static solver's sparse Cholesky (SuiteSparse's CHOLMOD, Debian's
# libsuitesparse-dev; its 5.x ships no CMake package, so found by name).
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
target_include_directories(latdem SYSTEM PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(latdem PRIVATE ${CHOLMOD_LIBRARY})

# The random lattice's constrained Delaunay triangulation and the domain's
# Boolean operations (CGAL 5.5, header-only). Only lattice/random_lattice.cpp
# and lattice/domain.cpp include CGAL, and they are compiled apart: CGAL's
# target adds -frounding-math (for its interval arithmetic), which must not
# reach the engine's hot loops. Their objects go into latdem; CGAL's libraries
# (GMP, MPFR: the exact fallback of the predicates, and the exact numbers of
# the domain's Boolean operations) are linked, not its flags.
find_package(CGAL REQUIRED)
add_library(latdem_random_lattice OBJECT lattice/random_lattice.cpp lattice/domain.cpp)
if(BUILD_SHARED_LIBS)
  set_target_properties(latdem_random_lattice PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
target_include_directories(latdem_random_lattice PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(latdem_random_lattice PRIVATE ${LATDEM_WARNINGS} -ffp-contract=off)
target_link_libraries(latdem_random_lattice PRIVATE CGAL::CGAL fmt::fmt Eigen3::Eigen)
target_link_libraries(latdem PRIVATE latdem_random_lattice)
if(LATDEM_SANITIZE)
  # CGAL's arrangements (the domain's Boolean operations) downcast their
  # half-edge records to faces by design (CGAL/Arrangement_2/
  # Arrangement_2_iterators.h), which UBSan's vptr check reports as a wrong
  # dynamic type. Only that check is off, and only in these two files.
  target_compile_options(latdem_random_lattice PRIVATE -fno-sanitize=vptr)
endif()

# The vector passes: sqrt must not set errno (or it does not vectorise).
# -Wno-psabi: simd.hpp's vectors cross only inlined calls, never an ABI boundary.
set_source_files_properties(dem/spring_runs.cpp dem/indexed_springs.cpp dem/velocity_verlet.cpp dem/simulation_sweep.cpp
                            dem/kinetic_energy.cpp dem/supernodal_kernels.cpp dem/triangle_elements.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-Wno-psabi")

