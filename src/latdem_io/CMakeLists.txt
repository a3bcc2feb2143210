# Case files, result writers and the run driver around the engine.
add_library(latdem_io
  toml_reader.cpp
  case_loader.cpp
  case_setup.cpp
  resolved_case.cpp
  history_csv.cpp
  vtu_writer.cpp
  run_case.cpp
  checkpoint.cpp
  fracture_output.cpp
  study.cpp
  lammps_export.cpp
)
add_library(latdem::io ALIAS latdem_io)
target_include_directories(latdem_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_options(latdem_io PRIVATE ${LATDEM_WARNINGS})
target_link_libraries(latdem_io PUBLIC latdem latdem_fem tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt)
