# Case files, result writers and the run driver around the engine.
add_library(latdem_io
  # case/: the case file, its keys (case_schema), checks and write-back
  case/toml_reader.cpp
  case/case_schema.cpp
  case/case_loader.cpp
  case/plausibility.cpp
  case/case_description.cpp
  case/resolved_case.cpp
  # setup/: the lattice, model, probes and time step a case builds (its walls and loads: parts/)
  setup/case_setup.cpp
  setup/memory_estimate.cpp
  setup/fem_partition.cpp
  setup/rank_holdings.cpp
  setup/gmsh_mesh.cpp
  # parts/: a case part per boundary kind (walls, loads, initial velocities)
  # and a lattice part per triangulated lattice kind: its keys, reading,
  # write-back and setup
  parts/wall_part.cpp
  parts/load_part.cpp
  parts/initial_velocity_part.cpp
  parts/lattice_part.cpp
  parts/random_lattice_part.cpp
  parts/mesh_lattice_part.cpp
  parts/clipped_hex_lattice_part.cpp
  # run/: the run driver, checkpoints, studies, the ranks a run is shared among
  run/ranks.cpp
  run/case_run.cpp
  run/run_case.cpp
  run/checkpoint.cpp
  run/study.cpp
  run/calibration.cpp
  # output/: what a run writes
  output/atomic_file.cpp
  output/history_csv.cpp
  output/vtu_writer.cpp
  output/snapshot_writer.cpp
  output/fracture_output.cpp
  output/crack_output.cpp
  output/lammps_export.cpp
)
add_library(latdem::io ALIAS latdem_io)
target_include_directories(latdem_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_options(latdem_io PRIVATE ${LATDEM_WARNINGS})
target_link_libraries(latdem_io PUBLIC latdem latdem_fem tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt)

# Gmsh (libgmsh, 4.8 or later) reads .msh/.geo files and meshes domains
# (setup/gmsh_module.cpp). Debian's libgmsh-dev ships no CMake config file: found by
# its header and library. Its header is a system header, so that its own
# warnings do not meet -Werror.
find_path(GMSH_INCLUDE_DIR gmsh.h)
find_library(GMSH_LIBRARY gmsh)
if(NOT GMSH_INCLUDE_DIR OR NOT GMSH_LIBRARY)
  message(FATAL_ERROR "Gmsh's C++ API was not found (gmsh.h: ${GMSH_INCLUDE_DIR}, libgmsh: ${GMSH_LIBRARY}). "
                      "Install it (Debian/Ubuntu: apt-get install libgmsh-dev) or point CMake at it with "
                      "-DGMSH_INCLUDE_DIR=<dir of gmsh.h> -DGMSH_LIBRARY=<path of libgmsh.so>.")
endif()
# libgmsh pulls in about 95 shared libraries (OpenCASCADE, FLTK, ...) whose
# start-up costs a few tenths of a second, so it lives in a module that
# setup/gmsh_mesh.cpp loads with dlopen only when a case needs a mesh. The module
# carries its own copy of the triangulation code it calls.
add_library(latdem_gmsh MODULE setup/gmsh_module.cpp ${PROJECT_SOURCE_DIR}/src/latdem/lattice/triangulation.cpp)
target_include_directories(latdem_gmsh PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(latdem_gmsh SYSTEM PRIVATE ${GMSH_INCLUDE_DIR})
target_compile_options(latdem_gmsh PRIVATE ${LATDEM_WARNINGS} -ffp-contract=off)
set_target_properties(latdem_gmsh PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(latdem_gmsh PRIVATE ${GMSH_LIBRARY} fmt::fmt OpenMP::OpenMP_CXX)
# --no-undefined makes a library the module lacks a link error here rather
# than a dlopen error at run time. Not under clang's sanitizers: clang links
# their runtimes (ASan, UBSan, libFuzzer's __sanitizer_cov_trace_* hooks) into
# the executable only, and a shared object leaves their symbols undefined for
# the executable to supply when it is loaded (GCC's sanitizers link
# libasan.so into the module, so there it stays on).
if(NOT (CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND (LATDEM_SANITIZE OR CMAKE_CXX_FLAGS MATCHES "-fsanitize")))
  target_link_options(latdem_gmsh PRIVATE -Wl,--no-undefined)
endif()
install(TARGETS latdem_gmsh LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/latdem)

add_dependencies(latdem_io latdem_gmsh)
target_link_libraries(latdem_io PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(latdem_io PRIVATE
  LATDEM_GMSH_MODULE_NAME="$<TARGET_FILE_NAME:latdem_gmsh>"
  LATDEM_GMSH_MODULE_RELATIVE="${CMAKE_INSTALL_LIBDIR}/latdem/$<TARGET_FILE_NAME:latdem_gmsh>"
  LATDEM_GMSH_MODULE_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/latdem/$<TARGET_FILE_NAME:latdem_gmsh>"
  LATDEM_GMSH_MODULE_BUILT="$<TARGET_FILE:latdem_gmsh>")
