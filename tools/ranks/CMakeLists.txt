# The MPI layer of the redmill executable (docs/mpi.md): a static library, not installed and not
# exported, so that MPI stays private to the executable and the installed libraries do not
# depend on it.
if(REDMILL_MPI)
  add_library(redmill_ranks STATIC ranks.cpp mpi_backend.cpp)
  target_link_libraries(redmill_ranks PRIVATE MPI::MPI_C)
  # The C interface only (OpenMPI and MPICH would pull in their deprecated C++ bindings).
  target_compile_definitions(redmill_ranks PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
else()
  add_library(redmill_ranks STATIC ranks.cpp single_backend.cpp)
endif()
target_include_directories(redmill_ranks PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(redmill_ranks PUBLIC redmill::planner)
