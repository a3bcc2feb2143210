# Runs over MPI ranks (docs/parallel.md): the slab domain the fused step
# asks for (latdem/dem/step_domain.hpp), the MPI session, and the run over
# ranks the command line and the Python module drive (distributed_run.hpp).
# Built with -DLATDEM_MPI=ON (scripts/build.sh), against Debian's Open MPI.
add_library(latdem_mpi mpi_domain.cpp mpi_session.cpp rank_reductions.cpp distributed_run.cpp)
add_library(latdem::mpi ALIAS latdem_mpi)
target_include_directories(latdem_mpi PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_options(latdem_mpi PRIVATE ${LATDEM_WARNINGS})
target_link_libraries(latdem_mpi PUBLIC latdem latdem_io MPI::MPI_CXX fmt::fmt)
