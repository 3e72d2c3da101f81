// Data-parallel training across processes on c10d (Gloo over TCP on CPU; NCCL on CUDA where
// LibTorch has it). The rank and world come
// from torchrun's variables, or Slurm's, or Open MPI's; one process without them is world 1 and
// never touches the network. LibTorch 1.13's C++ API has no DistributedDataParallel, so the
// gradients are averaged here, all parameters' gradients in one flattened all-reduce.
#pragma once

#include <torch/torch.h>

#include <memory>
#include <string>
#include <vector>

namespace cdas {

struct DistributedEnv {
  int rank = 0, world = 1, local_rank = 0;
  std::string addr = "127.0.0.1";
  int port = 29500;
  std::string launcher;  // torchrun | slurm | openmpi | "" (one process)
  // Under torchrun's elastic agent (TORCHELASTIC_USE_AGENT_STORE=True) the agent already serves the
  // TCPStore on MASTER_PORT: every rank connects as a client, under the key prefix PyTorch's env://
  // rendezvous uses ("/worker/attempt_<TORCHELASTIC_RESTART_COUNT>").
  bool agent_store = false;
  std::string store_prefix;

  // Reads RANK / WORLD_SIZE / LOCAL_RANK / MASTER_ADDR / MASTER_PORT (torchrun), else
  // SLURM_PROCID / SLURM_NTASKS / SLURM_LOCALID, else OMPI_COMM_WORLD_RANK / _SIZE / _LOCAL_RANK
  // (MASTER_ADDR and MASTER_PORT default to 127.0.0.1:29500 for the last two), and
  // TORCHELASTIC_USE_AGENT_STORE / TORCHELASTIC_RESTART_COUNT. Throws
  // ConfigError naming the variable when a value is not an integer or out of range.
  static DistributedEnv from_environment();
  std::string where() const;  // "rank R of W at ADDR:PORT"
};

class ProcessGroup {
 public:
  // Rendezvous through a TCPStore at addr:port (rank 0 listens) and a Gloo group (an NCCL group
  // when device is CUDA and the build has NCCL); waits at most timeout_s for every rank, and every
  // collective fails after timeout_s (a dead rank).
  ProcessGroup(const DistributedEnv& env, double timeout_s, torch::Device device = torch::kCPU);
  // Whether this build carries c10d's NCCL group (CMake found ProcessGroupNCCL in LibTorch).
  static bool nccl_available();
  ~ProcessGroup();
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  int rank() const;
  int world() const;
  // Rank 0's values into every rank's tensors, in place (one flattened broadcast).
  void broadcast(const std::vector<torch::Tensor>& tensors);
  // The mean over ranks of each tensor, in place (one flattened all-reduce).
  void average(const std::vector<torch::Tensor>& tensors);
  double average(double value);
  void barrier();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Averages the gradients of every parameter of the optimiser's groups over the ranks (a no-op
// without a group). Parameters without a gradient on this step (IQL's other networks) are left
// alone: every rank runs the same code, so every rank has the same set.
void average_gradients(ProcessGroup* group, torch::optim::Optimizer& optimizer);

}  // namespace cdas
