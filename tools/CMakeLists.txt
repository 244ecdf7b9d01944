# The redmill executable: every tools/cmd_*.cpp adds one subcommand through the registry.
# The synthetic cell lives in ../cellsim (a static library, not installed).
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(redmill ${command_sources})
set(redmill_tool_libs redmill::modal)
foreach(module fitting idw robot stability planner robotprog)
  if(TARGET redmill::${module})
    list(APPEND redmill_tool_libs redmill::${module})
  endif()
endforeach()
target_link_libraries(redmill PRIVATE ${redmill_tool_libs} CLI11::CLI11 nlohmann_json::nlohmann_json
                      fmt::fmt)
target_link_libraries(redmill PRIVATE redmill_cellsim)
# The MPI layer (a static library; MPI linked only when REDMILL_MPI).
add_subdirectory(ranks)
target_link_libraries(redmill PRIVATE redmill_ranks)
target_include_directories(redmill PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(redmill PRIVATE REDMILL_DATASETS_DIR="${PROJECT_SOURCE_DIR}/datasets"
  REDMILL_INSTALLED_DATASETS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/redmill/datasets")
set_target_properties(redmill PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS redmill RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
