# libFuzzer harnesses (LATDEM_FUZZ=ON). Needs clang; scripts/fuzz.sh
# configures build-fuzz/ so that every library is built with
# -fsanitize=fuzzer-no-link,address,undefined, and links the harness here
# with -fsanitize=fuzzer (libFuzzer's main).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LATDEM_FUZZ needs clang (libFuzzer); configure with CXX=clang++ (scripts/fuzz.sh does)")
endif()

add_executable(fuzz_case_loader fuzz_case_loader.cpp)
target_compile_options(fuzz_case_loader PRIVATE ${LATDEM_WARNINGS} -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_case_loader PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_case_loader PRIVATE latdem_io)
set_target_properties(fuzz_case_loader PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_executable(fuzz_checkpoint_reader fuzz_checkpoint_reader.cpp)
target_compile_options(fuzz_checkpoint_reader PRIVATE ${LATDEM_WARNINGS} -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_checkpoint_reader PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_checkpoint_reader PRIVATE latdem_io)
set_target_properties(fuzz_checkpoint_reader PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
