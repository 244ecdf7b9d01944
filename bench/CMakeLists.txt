# One Google Benchmark program per module: bench/<module>_bench.cpp.
foreach(module modal fitting idw robot stability planner)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}_bench.cpp AND TARGET redmill::${module})
    add_executable(redmill_${module}_bench ${module}_bench.cpp)
    target_link_libraries(redmill_${module}_bench PRIVATE redmill::${module} benchmark::benchmark)
    target_include_directories(redmill_${module}_bench PRIVATE ${PROJECT_SOURCE_DIR})
  endif()
endforeach()
if(TARGET redmill_planner_bench)
  target_link_libraries(redmill_planner_bench PRIVATE redmill_cellsim)  # the synthetic cell
endif()
add_executable(redmill_dri_bench stability_bench_dri.cpp)  # issue 7: dynamic response (stability)
target_link_libraries(redmill_dri_bench PRIVATE redmill::stability benchmark::benchmark)
if(TARGET redmill_planner_bench)  # issue 19: a 1e5-point path with the path shortcuts
  add_executable(redmill_planner_path_bench planner_path_bench.cpp)
  target_link_libraries(redmill_planner_path_bench PRIVATE redmill::planner redmill_cellsim)
  target_include_directories(redmill_planner_path_bench PRIVATE ${PROJECT_SOURCE_DIR})
endif()
if(TARGET redmill_planner_bench)  # issue 17: regret of the plan against the cell's ground truth
  add_executable(redmill_regret_bench regret_bench.cpp)
  target_link_libraries(redmill_regret_bench PRIVATE redmill::planner redmill_cellsim)
  target_include_directories(redmill_regret_bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(redmill_regret_bench PRIVATE REDMILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
