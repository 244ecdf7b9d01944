# The shared TOML job reader (tools/milling_job.cpp, part of the redmill executable) is also
# compiled here so that the stability suite can test it.
add_library(redmill_test_milling_job STATIC ${PROJECT_SOURCE_DIR}/tools/milling_job.cpp)
target_link_libraries(redmill_test_milling_job PUBLIC redmill::stability
                      PRIVATE tomlplusplus::tomlplusplus)
target_include_directories(redmill_test_milling_job PUBLIC ${PROJECT_SOURCE_DIR})
redmill_add_test_suite(stability LIBS redmill_test_milling_job)
