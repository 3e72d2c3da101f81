find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(test_sim
  test_config.cpp
  test_actions.cpp
  test_belief.cpp
  test_policies.cpp
  test_team.cpp
  test_evaluate.cpp
  test_cast.cpp)
target_link_libraries(test_sim PRIVATE cdas_sim GTest::gtest_main)
if(TARGET cdas)
  target_compile_definitions(test_sim PRIVATE CDAS_BIN="$<TARGET_FILE:cdas>"
                                              CDAS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(test_sim cdas)
endif()
gtest_discover_tests(test_sim DISCOVERY_TIMEOUT 60)
