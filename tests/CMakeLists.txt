# One test executable per layer, from the folder of the layer it tests (tests/<layer>/), linked to
# that layer's library and what its fixtures need: every test builds its configs with
# parse_config (config/config.h), which needs no LibTorch, the team tests drive search policies,
# the planner and explain tests train tiny models. Shared helpers are in support/.
find_package(GTest REQUIRED)
include(GoogleTest)

# TORCH: the test includes LibTorch and loads the precompiled <torch/torch.h> (CMakeLists.txt,
# cdas_torch_pch), except in its sources listed after WITHOUT_TORCH.
function(cdas_layer_test layer)
  cmake_parse_arguments(T "TORCH" "" "LIBS;SOURCES;WITHOUT_TORCH" ${ARGN})
  add_executable(test_${layer} ${T_SOURCES})
  target_include_directories(test_${layer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(test_${layer} PRIVATE ${T_LIBS} cdas_config GTest::gtest_main)
  target_compile_definitions(test_${layer} PRIVATE CDAS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  if(TARGET cdas)
    target_compile_definitions(test_${layer} PRIVATE CDAS_BIN="$<TARGET_FILE:cdas>")
    add_dependencies(test_${layer} cdas)
  endif()
  if(T_TORCH)
    cdas_torch_pch(test_${layer} WITHOUT ${T_WITHOUT_TORCH})
  endif()
  gtest_discover_tests(test_${layer} DISCOVERY_TIMEOUT 120)
endfunction()

cdas_layer_test(core LIBS cdas_core SOURCES core/test_config.cpp core/test_process.cpp core/test_shipped_configs.cpp core/test_stats.cpp core/test_zip_check.cpp core/test_parallel.cpp)
cdas_layer_test(sim LIBS cdas_sim cdas_policies SOURCES sim/test_actions.cpp sim/test_belief.cpp sim/test_team.cpp)
cdas_layer_test(policies LIBS cdas_policies SOURCES policies/test_policies.cpp policies/test_cast.cpp policies/test_plan_gain.cpp policies/test_rollout.cpp policies/test_lookahead.cpp
                policies/test_gain_maps.cpp)
cdas_layer_test(eval LIBS cdas_eval SOURCES eval/test_evaluate.cpp)
cdas_layer_test(datasets TORCH LIBS cdas_datasets cdas_windows SOURCES datasets/test_data.cpp datasets/test_select.cpp datasets/test_windows.cpp datasets/test_hostile_inputs.cpp
  WITHOUT_TORCH datasets/test_data.cpp datasets/test_select.cpp datasets/test_hostile_inputs.cpp)

# cdas itself loads no LibTorch (it starts in milliseconds: scripts/bench_startup.py); cdas-torch,
# beside it, runs what needs a model.
if(TARGET cdas)
  add_test(NAME CdasLinksNoLibTorch
           COMMAND sh -c "ldd $<TARGET_FILE:cdas> > cdas_ldd.txt && grep -q libyaml-cpp cdas_ldd.txt && ! grep -E 'libtorch|libc10' cdas_ldd.txt && ldd $<TARGET_FILE:cdas-torch> | grep -q libtorch"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()

# Every subcommand against hostile inputs and outputs, each with the outcome it must have
# (scripts/hostile_inputs.py; its counts are in docs/hardening.md).
if(TARGET cdas)
  # Under the sanitizers, without the cases that start LibTorch (seconds each there; the fuzzers
  # cover its readers).
  set(CDAS_HOSTILE_ARGS "")
  if(CDAS_SANITIZE)
    set(CDAS_HOSTILE_ARGS --skip-torch)
  endif()
  add_test(NAME HostileInputsHaveTheirExpectedOutcomes
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/hostile_inputs.py --cdas $<TARGET_FILE:cdas> ${CDAS_HOSTILE_ARGS})
endif()

# h5py (Debian's /usr/bin/python3) reads a generated file: shapes and a few values.
if(TARGET cdas)
  add_test(NAME EpisodesReadableWithH5py
           COMMAND sh -c "$<TARGET_FILE:cdas> generate -q --set grid.rows=8 --set grid.cols=8 --set data.episodes=20 --set data.steps=12 -o h5py_check.h5 && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/support/check_episodes.py h5py_check.h5 20 12 8 8"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()

cdas_layer_test(models TORCH LIBS cdas_models cdas_planner SOURCES models/test_models.cpp models/test_bundle.cpp)
# The models' and planners' suites once more with each convolution path forced (CDAS_DIRECT_CONV), so
# that both run whichever one this host picks by default.
foreach(path 0 1)
  foreach(layer models planner)
    add_test(NAME ${layer}_with_CDAS_DIRECT_CONV_${path} COMMAND test_${layer})
    set_tests_properties(${layer}_with_CDAS_DIRECT_CONV_${path} PROPERTIES ENVIRONMENT CDAS_DIRECT_CONV=${path})
  endforeach()
endforeach()
cdas_layer_test(trainers TORCH LIBS cdas_trainers SOURCES trainers/test_training.cpp trainers/test_distributed.cpp)
cdas_layer_test(planner TORCH LIBS cdas_planner cdas_trainers SOURCES planner/test_planner.cpp planner/test_baselines.cpp)
cdas_layer_test(explain TORCH LIBS cdas_explain cdas_trainers SOURCES explain/test_coverage_bound.cpp explain/test_optimism_bias.cpp
  WITHOUT_TORCH explain/test_coverage_bound.cpp)
cdas_layer_test(bench LIBS cdas_bench SOURCES bench/test_bench.cpp)
cdas_layer_test(view LIBS cdas_view SOURCES view/test_view.cpp)
cdas_layer_test(extending TORCH LIBS cdas_eval cdas_models SOURCES extending/test_extending.cpp extending/test_extending_model.cpp
  WITHOUT_TORCH extending/test_extending.cpp)

# numpy alone (Debian's /usr/bin/python3) reads an exported bundle and checks it against C++.
add_executable(write_bundle_fixture support/write_bundle_fixture.cpp)
target_include_directories(write_bundle_fixture PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(write_bundle_fixture PRIVATE cdas_models)
cdas_torch_pch(write_bundle_fixture)
add_test(NAME BundleReadableWithNumpy
         COMMAND sh -c "$<TARGET_FILE:write_bundle_fixture> ${CMAKE_CURRENT_BINARY_DIR}/py_check && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/support/check_bundle.py ${CMAKE_CURRENT_BINARY_DIR}/py_check/bundle_py ${CMAKE_CURRENT_BINARY_DIR}/py_check/bundle_py.expected.json"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

add_subdirectory(layers)

# The Python package (python/) with pytest, against the C++ it binds, and its examples.
if(TARGET cdas_python AND TARGET cdas)
  set(CDAS_PYTHON_ENV "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CDAS_BIN=$<TARGET_FILE:cdas>;CDAS_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  add_test(NAME PythonPackage
           COMMAND ${CDAS_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME PythonQuickstartExample
           COMMAND ${CDAS_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/quickstart.py --trials 20
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME PythonTrainYourOwnExample
           COMMAND ${CDAS_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/train_your_own.py --episodes 200 --epochs 3 --trials 20
                   --out ${CMAKE_CURRENT_BINARY_DIR}/train_your_own
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # make install: both programs and the package, usable from the prefix.
  set(prefix ${CMAKE_CURRENT_BINARY_DIR}/install_check)
  add_test(NAME InstallPutsTheProgramsAndThePythonPackageInThePrefix
           COMMAND sh -c "rm -rf ${prefix} && ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${prefix} > /dev/null && ${prefix}/bin/cdas policies | grep -q eig_rollout && ${prefix}/bin/cdas export -q --checkpoint ${PROJECT_SOURCE_DIR}/checkpoints/1x16_sigma0.0625_return -o ${prefix}/bundle && test -f ${prefix}/bundle/model.safetensors && cd / && PYTHONPATH=${prefix}/lib/python3/dist-packages ${CDAS_PYTHON_EXECUTABLE} -c \"import cdas; assert cdas.__file__.startswith('${prefix}'), cdas.__file__; assert 'das' in cdas.policy_names()\"")
  set_tests_properties(PythonPackage PythonQuickstartExample PythonTrainYourOwnExample PROPERTIES ENVIRONMENT "${CDAS_PYTHON_ENV}")
endif()

# The result scripts (results_table.py, pick_best.py, cost_with_sensing.py, recovery_by_cost.py, plot_eval.py) on the output of a tiny `cdas evaluate`.
if(TARGET cdas)
  add_test(NAME ResultScriptsReadEvaluateOutput
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_result_scripts.py $<TARGET_FILE:cdas> ${PROJECT_SOURCE_DIR}/scripts)
endif()

# render_trace.py (animations of a trial) on a real trace of two policies.
if(TARGET cdas)
  add_test(NAME RenderTraceAnimatesATrialOfTwoPolicies
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_render_trace.py $<TARGET_FILE:cdas> ${PROJECT_SOURCE_DIR}/scripts)
endif()

# cdas view's page in Debian's chromium, headless.
if(TARGET cdas)
  add_test(NAME ViewerWorksInARealBrowser
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/test_viewer.py $<TARGET_FILE:cdas>)
endif()

# The repository stands on its own: no work-log labels, no paths outside it; and every shipped
# checkpoint is used by an eval config or a test and listed in checkpoints/README.md as it is.
add_test(NAME RepositoryHasNoWorkLogLabelsOrOutsidePaths
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_repo_guard.py ${PROJECT_SOURCE_DIR})
add_test(NAME CheckpointsAreUsedAndListed
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/checkpoints_table.py)
if(TARGET cdas)
  add_test(NAME ConfigDocsAreWhatTheKeysDescribe
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/config_docs.py $<TARGET_FILE:cdas>)
endif()
