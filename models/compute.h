// Where and on how many threads the models run.
#pragma once

#include <torch/torch.h>

#include <string>

namespace cdas {

// The config's `device`: cpu, cuda (an error naming the key when CUDA is absent) or auto (CUDA
// when present, else the CPU).
torch::Device resolve_device(const std::string& name);

// Sets LibTorch's intra-op threads and, when the BLAS is OpenBLAS, its own thread pool (whose
// idle threads otherwise spin in sched_yield next to single-threaded workers); also tunes glibc's
// allocator to reuse large tensor buffers instead of mapping them anew on every call.
void set_compute_threads(int threads);

}  // namespace cdas
