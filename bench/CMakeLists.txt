# One Google Benchmark program per module: bench/<module>_bench.cpp.
foreach(module modal fitting idw robot stability planner)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}_bench.cpp AND TARGET redmill::${module})
    add_executable(redmill_${module}_bench ${module}_bench.cpp)
    target_link_libraries(redmill_${module}_bench PRIVATE redmill::${module} benchmark::benchmark)
    target_include_directories(redmill_${module}_bench PRIVATE ${PROJECT_SOURCE_DIR})
  endif()
endforeach()
