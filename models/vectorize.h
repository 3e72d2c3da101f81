// For the hand-written CPU loops of the models (fused graph attention, group norm + Mish): plain
// C++ that the compiler vectorises, built once per instruction set and picked at load time (the
// build's default target, x86-64, has no AVX). The sources that use it are compiled with
// -fopenmp-simd, so their "omp simd" reductions vectorise without -ffast-math.
//
// The highest clone is the build's choice (CMake's CDAS_KERNEL_ISA, default x86-64-v4): a build
// with x86-64-v3 runs the AVX2 code an AVX2-only host runs, on any host. models/cpu_isa.h says which
// clone this process runs.
#pragma once

#include "kernel_isa.h"

// Not under TSan: the clones' load-time resolver would run instrumented before TSan's runtime
// starts, and crash every binary at start-up.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
#define CDAS_HAS_VECTOR_CLONES 1
#if CDAS_KERNEL_ISA_LEVEL >= 4
#define CDAS_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#elif CDAS_KERNEL_ISA_LEVEL >= 3
#define CDAS_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define CDAS_VECTOR_CLONES
#endif
#else
#define CDAS_HAS_VECTOR_CLONES 0
#define CDAS_VECTOR_CLONES
#endif
