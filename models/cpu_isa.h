// Which instruction sets the CPU code of a run uses: cdas's own fused loops, oneDNN's
// convolutions, ATen's vectorised kernels and OpenBLAS's GEMM. `cdas bench` prints them, so that
// every timing names the code it timed. No LibTorch here.
#pragma once

#include <string>

namespace cdas {

// The clone of the fused loops that this process runs (the best the CPU supports, up to the
// build's CDAS_KERNEL_ISA): "x86-64-v4 (AVX-512)", "x86-64-v3 (AVX2, FMA)" or "x86-64 (SSE2)",
// followed by " (build max x86-64-v3)" when the build caps it below what the CPU has.
std::string kernel_isa();

// oneDNN's effective ISA ("avx512_core_bf16", "avx2", ...; ONEDNN_MAX_CPU_ISA caps it), or
// "unknown" when the loaded LibTorch does not expose it.
std::string onednn_isa();

// The vector extensions this CPU reports (/proc/cpuinfo flags): "AVX-512 (avx512f, avx512bw, ...)",
// "AVX2, FMA", "SSE only".
std::string cpu_vector_isa();

// OpenBLAS's kernel family ("Haswell", "SkylakeX", ...; OPENBLAS_CORETYPE overrides it), or
// "not OpenBLAS".
std::string openblas_core();

}  // namespace cdas
