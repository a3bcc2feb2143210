add_executable(latdem_cli main.cpp)
set_target_properties(latdem_cli PROPERTIES OUTPUT_NAME latdem RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_compile_options(latdem_cli PRIVATE ${LATDEM_WARNINGS})
target_compile_definitions(latdem_cli PRIVATE LATDEM_VERSION="${PROJECT_VERSION}"
  LATDEM_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools"
  LATDEM_INSTALLED_TOOLS_DIR="${CMAKE_INSTALL_DATADIR}/latdem/tools")
target_link_libraries(latdem_cli PRIVATE latdem_io CLI11::CLI11 OpenMP::OpenMP_CXX)
if(LATDEM_MPI)
  target_link_libraries(latdem_cli PRIVATE latdem_mpi)
  target_compile_definitions(latdem_cli PRIVATE LATDEM_WITH_MPI=1)
endif()
