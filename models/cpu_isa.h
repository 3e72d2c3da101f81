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

// Whether float convolutions on the CPU (without gradients, and training's forward) run cdas's direct
// convolution (models/direct_conv.h) rather than LibTorch's oneDNN call. CDAS_DIRECT_CONV=1 or 0 forces it; otherwise (auto) it is on
// where oneDNN runs below AVX-512 (an AVX2-only CPU, or ONEDNN_MAX_CPU_ISA capping it), or where
// oneDNN's ISA is unknown and the CPU has no AVX-512: on AVX2 the direct convolution is the faster,
// on AVX-512 oneDNN's. Read once per process.
bool direct_conv_enabled();
// What direct_conv_enabled chose and why, for reports: "cdas direct (auto: oneDNN avx2)", "oneDNN (CDAS_DIRECT_CONV=0)", ...
std::string convolution_path();

// The vector extensions this CPU reports (/proc/cpuinfo flags): "AVX-512 (avx512f, avx512bw, ...)",
// "AVX2, FMA", "SSE only".
std::string cpu_vector_isa();

// OpenBLAS's kernel family ("Haswell", "SkylakeX", ...; OPENBLAS_CORETYPE overrides it), or
// "not OpenBLAS".
std::string openblas_core();

}  // namespace cdas
