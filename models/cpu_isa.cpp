#include "models/cpu_isa.h"

#include <dlfcn.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "models/vectorize.h"

namespace cdas {

namespace {

const char* level_name(int level) {
  switch (level) {
    case 4: return "x86-64-v4 (AVX-512)";
    case 3: return "x86-64-v3 (AVX2, FMA)";
    default: return "x86-64 (SSE2)";
  }
}

int cpu_level() {
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) return 4;
  if (__builtin_cpu_supports("x86-64-v3")) return 3;
#endif
  return 1;
}

void* find_symbol(const char* name, const char* library) {
  if (void* f = dlsym(RTLD_DEFAULT, name)) return f;
  // oneDNN is a dependency of LibTorch's, loaded already when present: RTLD_NOLOAD never loads it.
  if (void* h = dlopen(library, RTLD_NOW | RTLD_NOLOAD)) return dlsym(h, name);
  return nullptr;
}

}  // namespace

std::string kernel_isa() {
  if (!CDAS_HAS_VECTOR_CLONES) return "x86-64 (SSE2; this compiler builds no clones)";
  const int cpu = cpu_level(), level = cpu < CDAS_KERNEL_ISA_LEVEL ? cpu : CDAS_KERNEL_ISA_LEVEL;
  std::string s = level_name(level);
  if (CDAS_KERNEL_ISA_LEVEL < cpu) s += std::string(" (build max ") + level_name(CDAS_KERNEL_ISA_LEVEL) + ")";
  return s;
}

std::string onednn_isa() {
  using GetIsa = int (*)();
  auto f = reinterpret_cast<GetIsa>(find_symbol("dnnl_get_effective_cpu_isa", "libdnnl.so.2"));
  if (!f) return "unknown";
  // dnnl_cpu_isa_t (oneDNN 2.x): each ISA's bits include those of the ones it extends.
  switch (f()) {
    case 0x1: return "sse41";
    case 0x3: return "avx";
    case 0x7: return "avx2";
    case 0x407: return "avx2_vnni";
    case 0xf: return "avx512_mic";
    case 0x1f: return "avx512_mic_4ops";
    case 0x27: return "avx512_core";
    case 0x67: return "avx512_core_vnni";
    case 0xe7: return "avx512_core_bf16";
    case 0x3e7: return "avx512_core_amx";
    default: {
      std::ostringstream o;
      o << "isa 0x" << std::hex << f();
      return o.str();
    }
  }
}

namespace {
struct ConvolutionChoice {
  bool direct = false;
  std::string why;
};

const ConvolutionChoice& convolution_choice() {
  static const ConvolutionChoice choice = [] {
    ConvolutionChoice c;
    const char* forced = std::getenv("CDAS_DIRECT_CONV");
    if (forced && (std::string(forced) == "0" || std::string(forced) == "1")) {
      c.direct = forced[0] == '1';
      c.why = std::string("CDAS_DIRECT_CONV=") + forced;
      return c;
    }
    const std::string isa = onednn_isa();
    if (isa != "unknown") {
      c.direct = isa.rfind("avx512", 0) != 0;
      c.why = "auto: oneDNN " + isa;
    } else {
      c.direct = cpu_level() < 4;
      c.why = std::string("auto: oneDNN's ISA unknown, CPU ") + (c.direct ? "without" : "with") + " AVX-512";
    }
    return c;
  }();
  return choice;
}
}  // namespace

bool direct_conv_enabled() { return convolution_choice().direct; }

std::string convolution_path() {
  const auto& c = convolution_choice();
  return std::string(c.direct ? "cdas direct" : "oneDNN") + " (" + c.why + ")";
}

std::string cpu_vector_isa() {
  std::ifstream f("/proc/cpuinfo");
  std::set<std::string> flags;
  for (std::string line; std::getline(f, line);)
    if (line.rfind("flags", 0) == 0) {
      std::istringstream words(line.substr(line.find(':') + 1));
      for (std::string w; words >> w;) flags.insert(w);
      break;
    }
  if (flags.empty()) return "unknown";
  std::string avx512;
  for (const char* x : {"avx512f", "avx512bw", "avx512vl", "avx512dq", "avx512_vnni", "avx512_bf16"})
    if (flags.count(x)) avx512 += (avx512.empty() ? "" : ", ") + std::string(x);
  if (flags.count("avx512f")) return "AVX-512 (" + avx512 + ")";
  if (flags.count("avx2")) return flags.count("fma") ? "AVX2, FMA" : "AVX2";
  if (flags.count("avx")) return "AVX";
  return "SSE only";
}

std::string openblas_core() {
  using GetName = char* (*)();
  auto f = reinterpret_cast<GetName>(dlsym(RTLD_DEFAULT, "openblas_get_corename"));
  return f ? f() : "not OpenBLAS";
}

}  // namespace cdas
