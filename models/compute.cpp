#include "models/compute.h"

#include <dlfcn.h>
#include <malloc.h>

#include "core/config_fields.h"

namespace cdas {

torch::Device resolve_device(const std::string& name) {
  if (name == "cuda") {
    if (!torch::cuda::is_available()) throw ConfigError("key 'device': cuda was asked for but CUDA is not available");
    return torch::kCUDA;
  }
  if (name == "auto" && torch::cuda::is_available()) return torch::kCUDA;
  return torch::kCPU;
}

void set_compute_threads(int threads) {
  // Keep freed tensor memory in the heap: with glibc's defaults every multi-megabyte activation is
  // mmap'd, page-faulted in zeroed and unmapped again on each call (measured: the 8x8 guidance
  // gradient for 100 plans took 179 ms this way and 25 ms with these settings).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
  torch::set_num_threads(threads);
  using SetThreads = void (*)(int);
  if (auto f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(threads);
}

}  // namespace cdas
