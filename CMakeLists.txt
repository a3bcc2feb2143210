cmake_minimum_required(VERSION 3.20)
project(latdem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LATDEM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LATDEM_WERROR "Treat warnings as errors" ON)

set(LATDEM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(LATDEM_WERROR)
  list(APPEND LATDEM_WARNINGS -Werror)
endif()

find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
# Eigen's scalar path in every target. Its packet paths (SSE2, or AVX2 and
# FMA where -march allows) round differently, and a template that one file
# compiles vectorised and another scalar is one function with two bodies:
# the linker keeps either, and which depends on inlining. A 3x3 inverse in
# the damage law picked up the vectorised body beside triangle_springs.cpp's
# scalar one and moved the random lattice's stiffnesses in the sanitizer
# build (-march=x86-64-v3, -O1). Eigen only builds small matrices here, once.
add_compile_definitions(EIGEN_DONT_VECTORIZE)

# AddressSanitizer + UndefinedBehaviorSanitizer on every target (scripts/test-sanitizers.sh).
# float-cast-overflow is not part of "undefined" in GCC or clang: an
# out-of-range double-to-int cast (a lattice size from a case file) is.
option(LATDEM_SANITIZE "Build every target with -fsanitize=address,undefined,float-cast-overflow" OFF)
if(LATDEM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer -fno-sanitize-recover=all)
  # GCC's -Wmaybe-uninitialized gives false positives under -fsanitize=address
  # (GCC's manual says so; GCC 12 flags std::regex's own code), which -Werror
  # would turn into build failures.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

# The Python module (python/, docs/python.md): on where Debian's pybind11-dev
# and Python's headers are found. Its libraries are then built
# position-independent, which the module needs and which changes no result.
option(LATDEM_PYTHON "Build the Python module (needs pybind11-dev and python3-dev)" ON)
if(LATDEM_PYTHON)
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  else()
    message(STATUS "latdem: no pybind11 or Python headers found, the Python module is not built")
    set(LATDEM_PYTHON OFF)
  endif()
endif()

# Runs over MPI ranks (src/latdem_mpi, docs/parallel.md): off by default, so
# that latdem builds and passes its tests where no MPI is installed;
# scripts/build.sh turns it on with Debian's Open MPI.
option(LATDEM_MPI "Build mpirun -np N latdem run (needs libopenmpi-dev)" OFF)
if(LATDEM_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

include(GNUInstallDirs)
add_subdirectory(src/latdem)
add_subdirectory(src/latdem_fem)
add_subdirectory(src/latdem_io)
if(LATDEM_MPI)
  add_subdirectory(src/latdem_mpi)
endif()
add_subdirectory(apps/latdem)
if(LATDEM_PYTHON)
  add_subdirectory(python)
endif()

# cmake --install build --prefix PREFIX: PREFIX/bin/latdem, the paper's cases
# in PREFIX/share/latdem/cases, the plotting tools the study calls in
# PREFIX/share/latdem/tools, the docs in PREFIX/share/doc/latdem.
install(TARGETS latdem_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY cases/ DESTINATION ${CMAKE_INSTALL_DATADIR}/latdem/cases)
install(DIRECTORY tools/ DESTINATION ${CMAKE_INSTALL_DATADIR}/latdem/tools FILES_MATCHING PATTERN "*.py")
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md ARCHITECTURE.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

option(LATDEM_BUILD_BENCHMARKS "Build the micro-benchmarks and the scaling benchmark in bench/ (needs Google Benchmark)" OFF)
if(LATDEM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(LATDEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# libFuzzer harnesses in tests/fuzz (clang only; scripts/fuzz.sh configures build-fuzz).
option(LATDEM_FUZZ "Build the libFuzzer harnesses in tests/fuzz (needs clang)" OFF)
if(LATDEM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
