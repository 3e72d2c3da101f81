#include "trainers/distributed.h"

#include <torch/csrc/distributed/c10d/PrefixStore.hpp>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#ifdef CDAS_WITH_NCCL
#include <torch/csrc/distributed/c10d/ProcessGroupNCCL.hpp>
#endif

#include <chrono>
#include <cstdlib>
#include <stdexcept>

#include "trainers/train_config.h"

namespace cdas {

namespace {

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : nullptr;
}

int env_int(const char* name, int lo, int hi) {
  const char* v = env(name);
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  if (end == v || *end != '\0' || x < lo || x > hi)
    throw ConfigError(std::string("environment variable ") + name + "='" + v + "': expected an integer in [" +
                      std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(x);
}

// The first line of a c10d error (they carry a C++ stack trace after it).
std::string first_line(const std::string& what) { return what.substr(0, what.find('\n')); }

}  // namespace

DistributedEnv DistributedEnv::from_environment() {
  DistributedEnv e;
  const char *rank = "RANK", *world = "WORLD_SIZE", *local = "LOCAL_RANK";
  if (env("WORLD_SIZE") || env("RANK")) {
    e.launcher = "torchrun";
  } else if (env("SLURM_NTASKS") && env("SLURM_PROCID")) {
    e.launcher = "slurm";
    rank = "SLURM_PROCID", world = "SLURM_NTASKS", local = "SLURM_LOCALID";
  } else if (env("OMPI_COMM_WORLD_SIZE") && env("OMPI_COMM_WORLD_RANK")) {
    e.launcher = "openmpi";
    rank = "OMPI_COMM_WORLD_RANK", world = "OMPI_COMM_WORLD_SIZE", local = "OMPI_COMM_WORLD_LOCAL_RANK";
  } else {
    return e;
  }
  if (!env(world)) throw ConfigError(std::string("environment variable ") + world + " is not set (launcher " + e.launcher + ")");
  if (!env(rank)) throw ConfigError(std::string("environment variable ") + rank + " is not set (launcher " + e.launcher + ")");
  e.world = env_int(world, 1, 65536);
  e.rank = env_int(rank, 0, e.world - 1);
  e.local_rank = env(local) ? env_int(local, 0, 65535) : 0;
  if (const char* a = env("MASTER_ADDR")) e.addr = a;
  if (env("MASTER_PORT")) e.port = env_int("MASTER_PORT", 1, 65535);
  if (e.launcher == "torchrun" && env("TORCHELASTIC_USE_AGENT_STORE") &&
      std::string(env("TORCHELASTIC_USE_AGENT_STORE")) == "True") {
    if (!env("TORCHELASTIC_RESTART_COUNT"))
      throw ConfigError("environment variable TORCHELASTIC_RESTART_COUNT is not set, but TORCHELASTIC_USE_AGENT_STORE is");
    e.agent_store = true;
    e.store_prefix = "/worker/attempt_" + std::to_string(env_int("TORCHELASTIC_RESTART_COUNT", 0, 1 << 30));
  }
  return e;
}

std::string DistributedEnv::where() const {
  return "rank " + std::to_string(rank) + " of " + std::to_string(world) + " at " + addr + ":" + std::to_string(port);
}

struct ProcessGroup::Impl {
  DistributedEnv env;
  double timeout_s = 0;
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> gloo;
#ifdef CDAS_WITH_NCCL
  c10::intrusive_ptr<c10d::ProcessGroupNCCL> nccl;  // set instead of gloo when training on CUDA
#endif
  bool on_device = false;                           // collectives take the tensors where they are (NCCL)

  template <class F>
  auto call(F&& f) -> decltype(f(*gloo)) {
#ifdef CDAS_WITH_NCCL
    if (nccl) return f(*nccl);
#endif
    return f(*gloo);
  }

  // Runs one collective; a failure (a rank died, timed out, or the network broke) becomes an
  // error that names this rank, the rendezvous address and the operation.
  template <class F>
  void run(const char* what, F&& f) {
    try {
      f()->wait();
    } catch (const std::exception& e) {
      throw std::runtime_error("distributed training, " + env.where() + ": " + what +
                               " failed (another rank stopped, or did not answer within train.dist_timeout_s = " +
                               std::to_string(static_cast<int>(timeout_s)) + " s): " + first_line(e.what()));
    }
  }
};

bool ProcessGroup::nccl_available() {
#ifdef CDAS_WITH_NCCL
  return true;
#else
  return false;
#endif
}

ProcessGroup::ProcessGroup(const DistributedEnv& env, double timeout_s, torch::Device device)
    : impl_(std::make_unique<Impl>()) {
  impl_->env = env;
  impl_->timeout_s = timeout_s;
  const auto timeout = std::chrono::milliseconds(static_cast<std::int64_t>(timeout_s * 1000));
  c10d::TCPStoreOptions opts;
  opts.port = static_cast<std::uint16_t>(env.port);
  opts.isServer = env.rank == 0 && !env.agent_store;
  opts.numWorkers = static_cast<std::size_t>(env.world);
  opts.waitWorkers = true;
  opts.timeout = timeout;
  try {
    auto tcp = c10::make_intrusive<c10d::TCPStore>(env.addr, opts);
    if (env.agent_store) impl_->store = c10::make_intrusive<c10d::PrefixStore>(env.store_prefix, tcp);
    else impl_->store = tcp;
  } catch (const std::exception& e) {
    if (env.agent_store)
      throw std::runtime_error("distributed training, " + env.where() +
                               ": cannot reach torchrun's store at MASTER_ADDR:MASTER_PORT within train.dist_timeout_s (" +
                               first_line(e.what()) + ")");
    throw std::runtime_error("distributed training, " + env.where() + ": " +
                             (env.rank == 0 ? "cannot listen at MASTER_ADDR:MASTER_PORT, or not every one of WORLD_SIZE = " +
                                                  std::to_string(env.world) + " ranks joined within train.dist_timeout_s"
                                            : std::string("cannot reach rank 0 at MASTER_ADDR:MASTER_PORT within train.dist_timeout_s")) +
                             " (" + first_line(e.what()) + ")");
  }
#ifdef CDAS_WITH_NCCL
  if (device.is_cuda()) {
    auto options = c10d::ProcessGroupNCCL::Options::create();
    options->timeout = timeout;
    try {
      impl_->nccl = c10::make_intrusive<c10d::ProcessGroupNCCL>(impl_->store, env.rank, env.world, options);
    } catch (const std::exception& e) {
      throw std::runtime_error("distributed training, " + env.where() + ": the NCCL group did not form (" +
                               first_line(e.what()) + ")");
    }
    impl_->on_device = true;
    return;
  }
#else
  (void)device;  // without NCCL, CUDA tensors go through Gloo by way of host memory
#endif
  auto options = c10d::ProcessGroupGloo::Options::create(timeout);
  options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname(env.addr == "localhost" ? "127.0.0.1" : env.addr));
  options->threads = 1;
  try {
    impl_->gloo = c10::make_intrusive<c10d::ProcessGroupGloo>(impl_->store, env.rank, env.world, options);
  } catch (const std::exception& e) {
    throw std::runtime_error("distributed training, " + env.where() + ": the Gloo group did not form within " +
                             "train.dist_timeout_s = " + std::to_string(static_cast<int>(timeout_s)) +
                             " s; are all WORLD_SIZE = " + std::to_string(env.world) + " ranks running? (" +
                             first_line(e.what()) + ")");
  }
}

ProcessGroup::~ProcessGroup() = default;

int ProcessGroup::rank() const { return impl_->env.rank; }
int ProcessGroup::world() const { return impl_->env.world; }

namespace {
torch::Tensor flatten(const std::vector<torch::Tensor>& tensors, bool on_device) {
  std::vector<torch::Tensor> flat;
  for (const auto& t : tensors) flat.push_back(t.detach().reshape({-1}).to(torch::kFloat32));
  torch::Tensor buf = torch::cat(flat);
  return on_device ? buf : buf.cpu();
}
void unflatten(const torch::Tensor& flat, const std::vector<torch::Tensor>& tensors) {
  torch::NoGradGuard g;
  std::int64_t offset = 0;
  for (const auto& t : tensors) {
    const std::int64_t n = t.numel();
    t.copy_(flat.narrow(0, offset, n).view(t.sizes()).to(t.device(), t.scalar_type()));
    offset += n;
  }
}
}  // namespace

void ProcessGroup::broadcast(const std::vector<torch::Tensor>& tensors) {
  if (tensors.empty()) return;
  std::vector<torch::Tensor> buf{flatten(tensors, impl_->on_device)};
  impl_->run("broadcast of the parameters", [&] { return impl_->call([&](auto& g) { return g.broadcast(buf); }); });
  unflatten(buf[0], tensors);
}

void ProcessGroup::average(const std::vector<torch::Tensor>& tensors) {
  if (tensors.empty()) return;
  std::vector<torch::Tensor> buf{flatten(tensors, impl_->on_device)};
  impl_->run("all-reduce of the gradients", [&] { return impl_->call([&](auto& g) { return g.allreduce(buf); }); });
  buf[0].div_(static_cast<double>(world()));
  unflatten(buf[0], tensors);
}

double ProcessGroup::average(double value) {
  std::vector<torch::Tensor> buf{torch::tensor({value}, torch::kFloat64)};
  if (impl_->on_device) buf[0] = buf[0].cuda();
  impl_->run("all-reduce of the loss", [&] { return impl_->call([&](auto& g) { return g.allreduce(buf); }); });
  return buf[0].cpu().item<double>() / world();
}

void ProcessGroup::barrier() {
  impl_->run("barrier", [&] { return impl_->call([&](auto& g) { return g.barrier(); }); });
}

void average_gradients(ProcessGroup* group, torch::optim::Optimizer& optimizer) {
  if (!group || group->world() == 1) return;
  std::vector<torch::Tensor> grads;
  for (auto& g : optimizer.param_groups())
    for (auto& p : g.params())
      if (p.grad().defined()) grads.push_back(p.grad());
  group->average(grads);
}

}  // namespace cdas
