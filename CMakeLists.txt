cmake_minimum_required(VERSION 3.18)
project(cdas LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries also go into the Python module (python/), a shared object, so everything is compiled
# -fPIC: executables too (they link as PIE all the same), so that the precompiled header below, built
# once, fits every source (with CMAKE_POSITION_INDEPENDENT_CODE executables would get -fPIE and
# parse <torch/torch.h> again).
add_compile_options(-fPIC)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ccache caches the objects that use the precompiled header only with this sloppiness (its manual,
# "Precompiled headers").
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime ${CCACHE_PROGRAM})
endif()

option(CDAS_BUILD_TESTS "Build the GoogleTest suite" ON)
# Sanitizer builds (make test-sanitize / test-tsan): address+undefined, or thread.
set(CDAS_SANITIZE "" CACHE STRING "empty, address (ASan + UBSan), thread (TSan), fuzzer (libFuzzer + ASan + UBSan, clang) or fuzzer-ubsan (libFuzzer + UBSan)")
if(CDAS_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(CDAS_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(CDAS_SANITIZE MATCHES "^fuzzer(-ubsan)?$")
  # make fuzz: clang's libFuzzer coverage plus ASan + UBSan on every library; the targets link
  # libFuzzer's main (tests/fuzz). fuzzer-ubsan leaves ASan out, several times faster for the long
  # campaigns (make fuzz-long), whose corpus is then replayed under ASan.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CDAS_SANITIZE=${CDAS_SANITIZE} needs clang (CXX=clang++), got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(CDAS_SANITIZE STREQUAL "fuzzer")
    set(CDAS_FUZZ_SANITIZERS address,undefined)
  else()
    set(CDAS_FUZZ_SANITIZERS undefined)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,${CDAS_FUZZ_SANITIZERS} -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=${CDAS_FUZZ_SANITIZERS})
elseif(NOT CDAS_SANITIZE STREQUAL "")
  message(FATAL_ERROR "CDAS_SANITIZE: expected empty, address, thread, fuzzer or fuzzer-ubsan, got '${CDAS_SANITIZE}'")
endif()
option(CDAS_BUILD_BENCH "Build the Google Benchmark targets" ON)
# The Python package (python/); off in the sanitizer builds, whose runtimes an interpreter does not load.
if(CDAS_SANITIZE STREQUAL "")
  option(CDAS_BUILD_PYTHON "Build the Python package cdas (pybind11)" ON)
else()
  option(CDAS_BUILD_PYTHON "Build the Python package cdas (pybind11)" OFF)
endif()
option(CDAS_BUILD_APPS "Build the cdas command-line app (needs yaml-cpp, spdlog, CLI11)" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)

# One library per layer, each compiled against a view of its own folders only
# (build/layers/<library>/<folder> -> the folder), and linked to the layers below it, whose views
# it inherits. An #include of a layer above is then "No such file" (tests/layers checks this).
# Data flows upward:
#   core -> sim -> policies -> eval ---------------------------.
#                           -> datasets -> models -> trainers  -> config -> explain, bench -> apps
#                                          models -> planner --'
# config composes every layer's config sections (config/config.h).
function(cdas_layer name)
  cmake_parse_arguments(L "" "" "FOLDERS;SOURCES;DEPS" ${ARGN})
  set(view ${CMAKE_BINARY_DIR}/layers/${name})
  file(REMOVE_RECURSE ${view})
  file(MAKE_DIRECTORY ${view})
  foreach(folder IN LISTS L_FOLDERS)
    get_filename_component(leaf ${folder} NAME)
    file(CREATE_LINK ${CMAKE_SOURCE_DIR}/${folder} ${view}/${leaf} SYMBOLIC)
  endforeach()
  add_library(${name} STATIC ${L_SOURCES})
  target_include_directories(${name} PUBLIC ${view})
  target_link_libraries(${name} PUBLIC ${L_DEPS})
endfunction()

# core: config fields and their reader/writers, errors, limits, logging, progress, files,
# statistics (no LibTorch, no Eigen).
cdas_layer(cdas_core FOLDERS src/core
  SOURCES src/core/build_info.cpp src/core/config_fields.cpp src/core/error_file.cpp src/core/files.cpp src/core/limits.cpp src/core/logging.cpp src/core/process.cpp src/core/progress.cpp
          src/core/stats.cpp src/core/zip_check.cpp
  DEPS yaml-cpp spdlog::spdlog nlohmann_json::nlohmann_json Threads::Threads ZLIB::ZLIB)

# sim: grid, actions, Kalman belief, costs, the team simulator and the Policy interface it calls.
cdas_layer(cdas_sim FOLDERS src/sim
  SOURCES src/sim/sim_config.cpp src/sim/actions.cpp src/sim/belief.cpp src/sim/policy.cpp src/sim/team.cpp
  DEPS cdas_core Eigen3::Eigen)

# policies: the search policies that need only the simulator (random, EIG, TS, CAST).
cdas_layer(cdas_policies FOLDERS src/policies
  SOURCES src/policies/registry.cpp src/policies/random.cpp src/policies/eig.cpp src/policies/ts.cpp
          src/policies/cast.cpp src/policies/plan_gain.cpp src/policies/rollout.cpp src/policies/lookahead.cpp src/policies/gain_maps.cpp
  DEPS cdas_sim)

# eval: trials of any registered policy, the censored metrics and paired differences.
cdas_layer(cdas_eval FOLDERS src/eval
  SOURCES src/eval/eval_config.cpp src/eval/evaluate.cpp src/eval/summary.cpp
  DEPS cdas_policies)

# datasets: HDF5 episode files, reward labels, generation, and the training windows (LibTorch).
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Torch REQUIRED)
set(CDAS_TORCH ${TORCH_LIBRARIES} ${CMAKE_DL_LIBS})

# The provenance every output records (core/build_info.h): regenerated at every build, rewritten only
# when the commit, the dirty flag or the build changed.
set(CDAS_BUILD_INFO_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(cdas_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${CDAS_BUILD_INFO_DIR}/cdas_build_info_values.h
          -DBUILD_TYPE=${CMAKE_BUILD_TYPE} "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          -DTORCH_VERSION=${Torch_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${CDAS_BUILD_INFO_DIR}/cdas_build_info_values.h
  COMMENT "cdas build info")
add_dependencies(cdas_core cdas_build_info)
target_include_directories(cdas_core PRIVATE ${CDAS_BUILD_INFO_DIR})
cdas_layer(cdas_datasets FOLDERS datasets
  SOURCES datasets/h5.cpp datasets/episodes.cpp datasets/labels.cpp datasets/generate.cpp datasets/select.cpp
  DEPS cdas_policies hdf5::hdf5)
# The training windows (LibTorch datasets over episode files): the only part of datasets/ that
# needs LibTorch, so that cdas's LibTorch-free commands can read and write episode files.
cdas_layer(cdas_windows FOLDERS datasets SOURCES datasets/windows.cpp DEPS cdas_datasets ${CDAS_TORCH})

# <torch/torch.h> takes 16 s of a LibTorch source's 20 to parse; precompiled once (in cdas_windows,
# the lowest library that uses it) and loaded by every source that includes it, it takes 6.
# cdas_torch_pch(target [WITHOUT sources]) gives a target that header; the sources listed after
# WITHOUT include no LibTorch and would only pay for loading it. docs/building.md has the figures.
option(CDAS_PCH "Precompile <torch/torch.h> for the sources that include it" ON)
function(cdas_torch_pch target)
  cmake_parse_arguments(P "" "" "WITHOUT" ${ARGN})
  if(NOT CDAS_PCH)
    return()
  endif()
  if(target STREQUAL "cdas_windows")
    target_precompile_headers(cdas_windows PRIVATE <torch/torch.h>)
  else()
    target_precompile_headers(${target} REUSE_FROM cdas_windows)
  endif()
  if(P_WITHOUT)
    set_source_files_properties(${P_WITHOUT} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
  endif()
endfunction()
cdas_torch_pch(cdas_windows)

# models: layers, U-Net, GAT, IQL nets, noise schedule, specs, and every way a trained model is
# read (checkpoints, bundles, safetensors).
cdas_layer(cdas_models FOLDERS models
  SOURCES models/layers.cpp models/unet.cpp models/gat.cpp models/iql.cpp models/schedule.cpp models/spec.cpp
          models/factory.cpp models/compute.cpp models/flops.cpp models/safetensors.cpp models/bundle.cpp
          models/checkpoint.cpp models/joint_frames.cpp models/cpu_isa.cpp models/direct_conv.cpp
  DEPS cdas_windows)
# The fused CPU loops are built once per instruction set up to CDAS_KERNEL_ISA and the best the CPU
# has is picked at load time; x86-64-v3 builds the code an AVX2-only host runs, on any host.
set(CDAS_KERNEL_ISA "x86-64-v4" CACHE STRING
    "Highest instruction set of the clones of cdas's fused CPU loops: x86-64-v4 (AVX-512), x86-64-v3 (AVX2) or x86-64")
set_property(CACHE CDAS_KERNEL_ISA PROPERTY STRINGS x86-64-v4 x86-64-v3 x86-64)
if(CDAS_KERNEL_ISA STREQUAL "x86-64-v4")
  set(CDAS_KERNEL_ISA_LEVEL 4)
elseif(CDAS_KERNEL_ISA STREQUAL "x86-64-v3")
  set(CDAS_KERNEL_ISA_LEVEL 3)
elseif(CDAS_KERNEL_ISA STREQUAL "x86-64")
  set(CDAS_KERNEL_ISA_LEVEL 1)
else()
  message(FATAL_ERROR "CDAS_KERNEL_ISA: expected x86-64-v4, x86-64-v3 or x86-64, got '${CDAS_KERNEL_ISA}'")
endif()
configure_file(${CMAKE_SOURCE_DIR}/models/kernel_isa.h.in ${CDAS_BUILD_INFO_DIR}/kernel_isa.h @ONLY)
target_include_directories(cdas_models PRIVATE ${CDAS_BUILD_INFO_DIR})
target_link_libraries(cdas_models PRIVATE ${CMAKE_DL_LIBS})
# clang refuses a precompiled header built without the -fopenmp-simd of the fused loops below (and
# clang 14 crashes on it), so under clang those two sources parse <torch/torch.h> themselves.
set(CDAS_SIMD_SOURCES "")
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(CDAS_SIMD_SOURCES models/gat.cpp models/layers.cpp)
endif()
cdas_torch_pch(cdas_models WITHOUT models/spec.cpp models/cpu_isa.cpp models/direct_conv.cpp ${CDAS_SIMD_SOURCES})

# trainers: one per model family, the training loop, checkpoint writing, data parallelism.
cdas_layer(cdas_trainers FOLDERS trainers
  SOURCES trainers/model_spec.cpp trainers/trajectory.cpp trainers/return.cpp trainers/distance.cpp trainers/iql.cpp
          trainers/diffuser.cpp trainers/checkpoint.cpp trainers/trainer.cpp trainers/distributed.cpp
  DEPS cdas_models)
cdas_torch_pch(cdas_trainers WITHOUT trainers/model_spec.cpp)
# Data-parallel training on CUDA uses c10d's NCCL group when this LibTorch carries one (the CUDA
# builds of PyTorch do; Debian's CPU LibTorch does not, and then Gloo is the only group).
option(CDAS_NCCL "Use LibTorch's NCCL process group for data-parallel training on CUDA when it has one" ON)
if(CDAS_NCCL AND TORCH_CUDA_LIBRARIES)
  find_file(CDAS_NCCL_HEADER torch/csrc/distributed/c10d/ProcessGroupNCCL.hpp PATHS ${TORCH_INCLUDE_DIRS} NO_DEFAULT_PATH)
  if(CDAS_NCCL_HEADER)
    target_compile_definitions(cdas_trainers PRIVATE CDAS_WITH_NCCL USE_C10D_NCCL)
    message(STATUS "cdas: data-parallel training on CUDA uses NCCL (${CDAS_NCCL_HEADER})")
  endif()
endif()

# planner: the guided sampler, plan decoding, and the policies that run trained models (D-AS,
# CD-AS, IQL, Diffusion Policy, Diffuser). It loads models; it never sees the trainers.
# The planner's policy names and summaries, without LibTorch (planner/catalog.h).
cdas_layer(cdas_planner_catalog FOLDERS src/planner SOURCES src/planner/catalog.cpp DEPS cdas_sim)
cdas_layer(cdas_planner FOLDERS src/planner
  SOURCES src/planner/decode.cpp src/planner/guided_sampler.cpp src/planner/learned.cpp
          src/planner/diffusion_planner.cpp src/planner/iql.cpp src/planner/diffusion_policy.cpp
          src/planner/diffuser.cpp
  DEPS cdas_models cdas_planner_catalog)
cdas_torch_pch(cdas_planner)

# config: the whole configuration, composed of every layer's sections (config/config.h). The
# sections of models, trainers and the planner are plain headers, so config sees those folders
# without linking their libraries: it, and everything cdas does without a model, needs no LibTorch.
cdas_layer(cdas_config FOLDERS src/config models trainers
  SOURCES src/config/config.cpp
  DEPS cdas_eval cdas_datasets cdas_planner_catalog)

# view: traces as one self-contained HTML page (cdas view); the page is src/view/viewer.html, compiled in.
file(READ ${CMAKE_SOURCE_DIR}/src/view/viewer.html CDAS_VIEWER_HTML)
configure_file(${CMAKE_SOURCE_DIR}/src/view/viewer_html.h.in ${CDAS_BUILD_INFO_DIR}/viewer_html.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/view/viewer.html)
cdas_layer(cdas_view FOLDERS src/view SOURCES src/view/view.cpp DEPS cdas_eval)
target_include_directories(cdas_view PRIVATE ${CDAS_BUILD_INFO_DIR})

# explain and bench: analyses and decision benchmarks over everything below.
cdas_layer(cdas_explain FOLDERS src/explain
  SOURCES src/explain/coverage_bound.cpp src/explain/optimism_bias.cpp
  DEPS cdas_config cdas_trainers cdas_planner)
cdas_torch_pch(cdas_explain WITHOUT src/explain/coverage_bound.cpp)
cdas_layer(cdas_bench FOLDERS src/bench
  SOURCES src/bench/report.cpp src/bench/decision_bench.cpp src/bench/op_profile.cpp
  DEPS cdas_config cdas_planner cdas_trainers)
cdas_torch_pch(cdas_bench WITHOUT src/bench/report.cpp)

# The fused CPU loops (graph attention, group norm + Mish; models/vectorize.h) carry "omp simd"
# reductions, vectorised without -ffast-math. -fno-trapping-math lets GCC turn their clamps into
# selects without AVX-512's masks: with trapping maths the AVX2 clone of group norm + Mish stayed
# scalar, 4x slower than the AVX-512 one (the values are the same; nothing here reads FP exceptions).
set_source_files_properties(models/gat.cpp models/layers.cpp PROPERTIES COMPILE_OPTIONS "-fopenmp-simd;-fno-trapping-math;-Wno-psabi")
# The direct convolution's product is written as vector multiply-adds; -ffp-contract=fast lets each
# be one FMA in the clones that have FMA (ISO C++ mode otherwise keeps a multiply and an add).
set_source_files_properties(models/direct_conv.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast;-fno-trapping-math;-Wno-psabi")

if(CDAS_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  # Two programs from one source (apps/README.md): cdas, without LibTorch, runs what needs no
  # model and hands every other command to cdas-torch, which runs them all.
  add_executable(cdas apps/cdas.cpp)
  target_compile_definitions(cdas PRIVATE CDAS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(cdas PRIVATE cdas_config cdas_view CLI11::CLI11)
  add_executable(cdas-torch apps/cdas.cpp)
  target_compile_definitions(cdas-torch PRIVATE CDAS_SOURCE_DIR="${CMAKE_SOURCE_DIR}" CDAS_WITH_TORCH)
  target_link_libraries(cdas-torch PRIVATE cdas_explain cdas_bench cdas_view CLI11::CLI11)
  cdas_torch_pch(cdas-torch)
  add_dependencies(cdas cdas-torch)
  install(TARGETS cdas cdas-torch RUNTIME DESTINATION bin)
endif()

if(CDAS_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(CDAS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CDAS_SANITIZE MATCHES "^fuzzer")
  add_subdirectory(tests/fuzz)
endif()

if(CDAS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(bench_sim bench/bench_sim.cpp)
  target_link_libraries(bench_sim PRIVATE cdas_policies benchmark::benchmark)
  add_executable(bench_planner bench/bench_planner.cpp)
  target_compile_definitions(bench_planner PRIVATE CDAS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(bench_planner PRIVATE cdas_planner benchmark::benchmark)
  cdas_torch_pch(bench_planner)
endif()
