# Benchmarks (configure with -DLATDEM_BUILD_BENCHMARKS=ON; see docs/performance.md):
#   bench/micro/    Google Benchmark: the spring force pass, the velocity-Verlet
#                   kernels, and a STREAM-like triad for the memory bandwidth
#   bench/micro/bench_floor.cpp  the Section 4 plate's floor
#   bench/scaling/  a full Simulation::step on plates of 1e4 ... 4e6 particles
#   bench/statics/  the static solver at scale, SLA updated against refactorised
# Built with the project's flags (Release: -O3, no -march=native), so they
# time the code latdem runs.
find_package(benchmark REQUIRED)

add_executable(latdem_bench_micro micro/bench_kernels.cpp)
target_compile_options(latdem_bench_micro PRIVATE ${LATDEM_WARNINGS})
target_link_libraries(latdem_bench_micro PRIVATE latdem benchmark::benchmark)
set_target_properties(latdem_bench_micro PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# The Section 4 plate's floor: sqrt and division throughput, a step's
# traffic in L2, and the plate's step beside them (docs/performance.md).
add_executable(latdem_bench_floor micro/bench_floor.cpp)
# As the engine's vector passes (src/latdem/CMakeLists.txt): no FMA, no errno, simd.hpp inlined only.
target_compile_options(latdem_bench_floor PRIVATE ${LATDEM_WARNINGS} -ffp-contract=off -fno-math-errno -Wno-psabi)
target_compile_definitions(latdem_bench_floor PRIVATE LATDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(latdem_bench_floor PRIVATE latdem_io benchmark::benchmark)
set_target_properties(latdem_bench_floor PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_executable(latdem_bench_scaling scaling/scaling.cpp)
target_compile_options(latdem_bench_scaling PRIVATE ${LATDEM_WARNINGS})
target_compile_definitions(latdem_bench_scaling PRIVATE LATDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(latdem_bench_scaling PRIVATE latdem_io)
set_target_properties(latdem_bench_scaling PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# The static solver at scale, and sequentially linear analysis with the
# factor updated against factorised afresh (bench/statics.sh).
add_executable(latdem_bench_statics statics/statics.cpp)
target_compile_options(latdem_bench_statics PRIVATE ${LATDEM_WARNINGS})
target_compile_definitions(latdem_bench_statics PRIVATE LATDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(latdem_bench_statics PRIVATE latdem_io)
set_target_properties(latdem_bench_statics PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
