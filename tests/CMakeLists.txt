include(GoogleTest)

# One executable per test file, named after it; each is discovered by ctest.
function(latdem_test source)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  # gtest assertion macros expand to if/else: a bare `if (...) EXPECT_...` is fine.
  # Aggregates with defaulted trailing members are initialised partly on purpose.
  target_compile_options(${name} PRIVATE ${LATDEM_WARNINGS} -Wno-dangling-else -Wno-missing-field-initializers)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE latdem_io latdem_fem GTest::gtest_main ${ARGN})
  target_compile_definitions(${name} PRIVATE
    LATDEM_BINARY="$<TARGET_FILE:latdem_cli>"
    LATDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LATDEM_BUILD_DIR="${PROJECT_BINARY_DIR}"
    LATDEM_CMAKE_COMMAND="${CMAKE_COMMAND}")
  add_dependencies(${name} latdem_cli)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB_RECURSE LATDEM_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/physics/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/regression/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
foreach(source ${LATDEM_TEST_SOURCES})
  latdem_test(${source})
endforeach()
# The exact sum's reference is MPFR's correctly rounded mpfr_sum (Debian's libmpfr-dev).
find_library(LATDEM_MPFR_LIBRARY mpfr REQUIRED)
target_link_libraries(test_exact_sum PRIVATE ${LATDEM_MPFR_LIBRARY})

# The Python module's tests (tests/python, pytest), where the module is built.
if(LATDEM_PYTHON)
  add_test(NAME python.pytest COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;LATDEM_BINARY=$<TARGET_FILE:latdem_cli>" COST 30)
endif()

# The docs against the program (tests/docs, pytest): the files, columns and
# fields docs/case-files.md lists and the commands README.md lists, against
# small runs of the command line. Needs only Python 3 and pytest.
# The Python found first may lack pytest (a pyenv one, say) where Debian's has it.
find_package(Python3 COMPONENTS Interpreter)
set(LATDEM_PYTEST_PYTHON "")
foreach(candidate ${Python3_EXECUTABLE} /usr/bin/python3)
  if(NOT LATDEM_PYTEST_PYTHON AND EXISTS "${candidate}")
    execute_process(COMMAND "${candidate}" -c "import pytest" RESULT_VARIABLE no_pytest OUTPUT_QUIET ERROR_QUIET)
    if(no_pytest EQUAL 0)
      set(LATDEM_PYTEST_PYTHON "${candidate}")
    endif()
  endif()
endforeach()
if(LATDEM_PYTEST_PYTHON)
  add_test(NAME docs.pytest COMMAND ${LATDEM_PYTEST_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/docs)
  set_tests_properties(docs.pytest PROPERTIES ENVIRONMENT "LATDEM_BINARY=$<TARGET_FILE:latdem_cli>")
else()
  message(WARNING "no Python with pytest (Debian's python3-pytest): docs.pytest is not registered")
endif()

# Runs over MPI ranks (tests/mpi: the slabs and halos in process, and pytest
# driving mpirun), where MPI is built.
if(LATDEM_MPI)
  latdem_test(${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_slabs.cpp latdem_mpi)
  find_package(Python3 COMPONENTS Interpreter)
  add_test(NAME mpi.pytest COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/mpi)
  # Alone on the machine: its ranks would otherwise share the cores with other tests.
  set_tests_properties(mpi.pytest PROPERTIES ENVIRONMENT "LATDEM_BINARY=$<TARGET_FILE:latdem_cli>" RUN_SERIAL TRUE
    TIMEOUT 1200)
endif()

# The regression anchor (tests/regression/golden.py): every output of the
# paper's cases, the benchmark cases and the MPI tests' configurations, bit
# for bit as golden.json records them; one test per entry, labelled
# golden-slow where a run takes over about 5 s (the sanitizer run leaves those out).
find_package(Python3 COMPONENTS Interpreter)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/regression/golden.json LATDEM_GOLDEN)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regression/golden.json)
string(JSON golden_count LENGTH "${LATDEM_GOLDEN}" entries)
math(EXPR golden_last "${golden_count} - 1")
foreach(k RANGE ${golden_last})
  # string(JSON ... ERROR_VARIABLE e) sets e to NOTFOUND where the member is there.
  string(JSON golden_name GET "${LATDEM_GOLDEN}" entries ${k} name)
  string(JSON golden_ranks ERROR_VARIABLE ranks_missing GET "${LATDEM_GOLDEN}" entries ${k} ranks)
  string(JSON golden_slow ERROR_VARIABLE slow_missing GET "${LATDEM_GOLDEN}" entries ${k} slow)
  if(ranks_missing STREQUAL "NOTFOUND" AND NOT LATDEM_MPI)
    continue()
  endif()
  add_test(NAME golden.${golden_name}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/golden.py
            --binary $<TARGET_FILE:latdem_cli> check ${golden_name})
  if(slow_missing STREQUAL "NOTFOUND")
    # COST: ctest starts the long runs first on a fresh build, which has no
    # timings of its own yet, so that they do not end the suite alone.
    set_tests_properties(golden.${golden_name} PROPERTIES LABELS golden-slow COST 30)
  else()
    set_tests_properties(golden.${golden_name} PROPERTIES LABELS golden)
  endif()
  if(ranks_missing STREQUAL "NOTFOUND")
    set_tests_properties(golden.${golden_name} PROPERTIES RUN_SERIAL TRUE)
  endif()
endforeach()
