# tests of cellsim/ (not a redmill:: module, so not redmill_add_test_suite).
if(NOT TARGET redmill_cellsim)
  return()
endif()
include(GoogleTest)
file(GLOB all_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB slow_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_slow_test.cpp)
set(unit_sources ${all_sources})
if(slow_sources)
  list(REMOVE_ITEM unit_sources ${slow_sources})
endif()
set(cellsim_test_libs redmill_cellsim nlohmann_json::nlohmann_json)
foreach(module fitting idw planner)
  if(TARGET redmill::${module})
    list(APPEND cellsim_test_libs redmill::${module})
  endif()
endforeach()
if(NOT REDMILL_BUILD_SLOW_TESTS)
  set(slow_sources "")
endif()
foreach(kind unit slow)
  set(sources ${${kind}_sources})
  if(NOT sources)
    continue()
  endif()
  set(target redmill_cellsim_${kind}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${cellsim_test_libs} redmill_test_support
                        GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    REDMILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    REDMILL_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${target}
    TEST_PREFIX "cellsim."
    PROPERTIES LABELS ${kind}
    DISCOVERY_TIMEOUT 120)
endforeach()
