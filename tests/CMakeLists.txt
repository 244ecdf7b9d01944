# Shared helpers for every suite (temporary folders, dataset paths, the process runner).
add_library(redmill_test_support STATIC support/test_support.cpp support/program_run.cpp)
target_include_directories(redmill_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(redmill_test_support PUBLIC redmill::modal GTest::gtest)
target_compile_definitions(redmill_test_support PRIVATE
  REDMILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" REDMILL_BINARY_DIR="${PROJECT_BINARY_DIR}")

# One suite per module folder, mirroring the library layout.
foreach(module modal fitting idw robot stability planner robotprog tools cellsim reliability examples)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
