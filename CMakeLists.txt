cmake_minimum_required(VERSION 3.18)
project(cdas LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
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
option(CDAS_BUILD_APPS "Build the cdas command-line app (needs yaml-cpp, spdlog, CLI11)" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# core: config, logging, progress, files (no LibTorch, no Eigen).
add_library(cdas_core STATIC
  src/core/config.cpp
  src/core/files.cpp
  src/core/limits.cpp
  src/core/logging.cpp
  src/core/progress.cpp
  src/core/stats.cpp
  src/bench/report.cpp)
target_include_directories(cdas_core PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR})
target_link_libraries(cdas_core PUBLIC yaml-cpp spdlog::spdlog nlohmann_json::nlohmann_json Threads::Threads)

# sim + search policies + evaluation: Eigen only.
add_library(cdas_sim STATIC
  src/sim/actions.cpp
  src/sim/belief.cpp
  src/sim/team.cpp
  src/policies/registry.cpp
  src/policies/random.cpp
  src/policies/eig.cpp
  src/policies/ts.cpp
  src/policies/cast.cpp
  src/eval/evaluate.cpp
  src/eval/summary.cpp
  src/explain/coverage_bound.cpp)
target_link_libraries(cdas_sim PUBLIC cdas_core Eigen3::Eigen)

# episodes: HDF5 files, reward labels, generation (no LibTorch).
find_package(HDF5 REQUIRED COMPONENTS C)
add_library(cdas_data STATIC
  datasets/h5.cpp
  datasets/episodes.cpp
  datasets/labels.cpp
  datasets/generate.cpp)
target_link_libraries(cdas_data PUBLIC cdas_sim hdf5::hdf5)

# LibTorch part: windowed datasets, models, trainers, diffusion sampler.
option(CDAS_WITH_TORCH "Build the LibTorch parts (datasets windows, models, trainers, planner)" ON)
if(CDAS_WITH_TORCH)
  find_package(Torch REQUIRED)
  add_library(cdas_learn STATIC
    datasets/windows.cpp
    models/layers.cpp
    models/unet.cpp
    models/gat.cpp
    models/iql.cpp
    models/schedule.cpp
    models/factory.cpp
    models/safetensors.cpp
    models/bundle.cpp
    trainers/checkpoint.cpp
    trainers/trajectory.cpp
    trainers/return.cpp
    trainers/distance.cpp
    trainers/iql.cpp
    trainers/diffuser.cpp
    trainers/trainer.cpp
    trainers/distributed.cpp
    src/diffusion/decode.cpp
    src/diffusion/guided_sampler.cpp
    src/diffusion/joint_frames.cpp
    src/policies/learned/learned.cpp
    src/policies/learned/diffusion_planner.cpp
    src/policies/learned/iql.cpp
    src/policies/learned/diffusion_policy.cpp
    src/policies/learned/diffuser.cpp
    src/bench/decision_bench.cpp
    src/explain/optimism_bias.cpp)
  target_link_libraries(cdas_learn PUBLIC cdas_data ${TORCH_LIBRARIES} ${CMAKE_DL_LIBS})
  # Data-parallel training on CUDA uses c10d's NCCL group when this LibTorch carries one (the CUDA
  # builds of PyTorch do; Debian's CPU LibTorch does not, and then Gloo is the only group).
  option(CDAS_NCCL "Use LibTorch's NCCL process group for data-parallel training on CUDA when it has one" ON)
  if(CDAS_NCCL AND TORCH_CUDA_LIBRARIES)
    find_file(CDAS_NCCL_HEADER torch/csrc/distributed/c10d/ProcessGroupNCCL.hpp PATHS ${TORCH_INCLUDE_DIRS} NO_DEFAULT_PATH)
    if(CDAS_NCCL_HEADER)
      target_compile_definitions(cdas_learn PRIVATE CDAS_WITH_NCCL USE_C10D_NCCL)
      message(STATUS "cdas: data-parallel training on CUDA uses NCCL (${CDAS_NCCL_HEADER})")
    endif()
  endif()
endif()

# The fused CPU loops (graph attention, group norm + Mish; models/vectorize.h) carry "omp simd"
# reductions, vectorised without -ffast-math.
if(CDAS_WITH_TORCH)
  set_source_files_properties(models/gat.cpp models/layers.cpp PROPERTIES COMPILE_OPTIONS "-fopenmp-simd;-Wno-psabi")
endif()

if(CDAS_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  add_executable(cdas apps/cdas.cpp)
  target_compile_definitions(cdas PRIVATE CDAS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(cdas PRIVATE cdas_sim cdas_data CLI11::CLI11)
  if(TARGET cdas_learn)
    target_link_libraries(cdas PRIVATE cdas_learn)
    target_compile_definitions(cdas PRIVATE CDAS_WITH_TORCH)
  endif()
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
  target_link_libraries(bench_sim PRIVATE cdas_sim benchmark::benchmark)
  if(TARGET cdas_learn)
    add_executable(bench_planner bench/bench_planner.cpp)
    target_compile_definitions(bench_planner PRIVATE CDAS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    target_link_libraries(bench_planner PRIVATE cdas_learn benchmark::benchmark)
  endif()
endif()
