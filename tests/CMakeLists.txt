find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(test_sim
  test_config.cpp
  test_actions.cpp
  test_belief.cpp
  test_policies.cpp
  test_team.cpp
  test_evaluate.cpp
  test_cast.cpp
  test_bench.cpp)
target_link_libraries(test_sim PRIVATE cdas_sim GTest::gtest_main)
if(TARGET cdas)
  target_compile_definitions(test_sim PRIVATE CDAS_BIN="$<TARGET_FILE:cdas>"
                                              CDAS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(test_sim cdas)
endif()
gtest_discover_tests(test_sim DISCOVERY_TIMEOUT 60)

add_executable(test_data test_data.cpp)
target_link_libraries(test_data PRIVATE cdas_data GTest::gtest_main)
gtest_discover_tests(test_data DISCOVERY_TIMEOUT 60)

# h5py (Debian's /usr/bin/python3) reads a generated file: shapes and a few values.
if(TARGET cdas)
  add_test(NAME EpisodesReadableWithH5py
           COMMAND sh -c "$<TARGET_FILE:cdas> generate -q --set grid.rows=8 --set grid.cols=8 --set data.episodes=20 --set data.steps=12 -o h5py_check.h5 && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_episodes.py h5py_check.h5 20 12 8 8"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()

if(TARGET cdas_learn)
  add_executable(test_learn test_windows.cpp test_models.cpp test_planner.cpp test_bundle.cpp test_baselines.cpp
                            test_distributed.cpp)
  target_link_libraries(test_learn PRIVATE cdas_learn GTest::gtest_main)
  if(TARGET cdas)
    target_compile_definitions(test_learn PRIVATE CDAS_BIN="$<TARGET_FILE:cdas>")
    add_dependencies(test_learn cdas)
  endif()
  gtest_discover_tests(test_learn DISCOVERY_TIMEOUT 120)
  # numpy alone (Debian's /usr/bin/python3) reads an exported bundle and checks it against C++.
  add_test(NAME BundleReadableWithNumpy
           COMMAND sh -c "CDAS_PY_CHECK_DIR=${CMAKE_CURRENT_BINARY_DIR}/py_check $<TARGET_FILE:test_learn> --gtest_filter=Bundle.WritesABundleForThePythonCheck && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_bundle.py ${CMAKE_CURRENT_BINARY_DIR}/py_check/bundle_py ${CMAKE_CURRENT_BINARY_DIR}/py_check/bundle_py.expected.json"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
