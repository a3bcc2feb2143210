# The Python module `latdem` (docs/python.md), built beside bin/latdem:
# build/python/latdem.*.so, importable with PYTHONPATH=build/python.
pybind11_add_module(latdem_python MODULE latdem_module.cpp py_values.cpp py_case.cpp py_simulation.cpp py_study.cpp py_ranks.cpp)
set_target_properties(latdem_python PROPERTIES OUTPUT_NAME latdem LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(latdem_python PRIVATE latdem::io)
target_compile_options(latdem_python PRIVATE ${LATDEM_WARNINGS})
# Under mpirun, a run from Python runs over the job's ranks (py_ranks.hpp).
if(LATDEM_MPI)
  target_link_libraries(latdem_python PRIVATE latdem_mpi)
  target_compile_definitions(latdem_python PRIVATE LATDEM_WITH_MPI=1)
endif()
# cmake --install: PREFIX/lib/python3/dist-packages, where Debian's python3 looks.
install(TARGETS latdem_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
