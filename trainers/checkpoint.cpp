#include "trainers/checkpoint.h"

#include <sstream>

#include "core/build_info.h"

#include "core/files.h"

namespace cdas {

namespace {

// Tensors are stored as "t0", "t1", ... with their names in one string (archive keys must not
// contain dots).
void write_state(torch::serialize::OutputArchive& out, const torch::nn::Module& m) {
  std::string names;
  int64_t i = 0;
  for (const auto& p : m.named_parameters(true)) {
    names += p.key() + "\n";
    out.write("t" + std::to_string(i++), p.value().detach().cpu());
  }
  for (const auto& b : m.named_buffers(true)) {
    names += b.key() + "\n";
    out.write("t" + std::to_string(i++), b.value().detach().cpu(), /*is_buffer=*/true);
  }
  out.write("names", c10::IValue(names));
}

}  // namespace

void save_checkpoint(const std::string& path, const CheckpointMeta& meta, const PlanModel& model, const PlanModel& ema,
                     torch::optim::Optimizer& optimizer) {
  torch::serialize::OutputArchive out;
  out.write("format", c10::IValue(std::string(kCheckpointFormat)));
  out.write("spec", c10::IValue(meta.spec.to_json()));
  out.write("config", c10::IValue(meta.config_json));
  out.write("dataset", c10::IValue(meta.dataset_json));
  out.write("step", c10::IValue(meta.step));
  out.write("provenance", c10::IValue(build_info_json()));
  if (meta.world > 1) out.write("world", c10::IValue(meta.world));
  if (meta.window_loss_count > 0) {
    out.write("window_loss_sum", c10::IValue(meta.window_loss_sum));
    out.write("window_loss_count", c10::IValue(meta.window_loss_count));
  }
  torch::serialize::OutputArchive m, e, o;
  write_state(m, *model.module);
  write_state(e, *ema.module);
  optimizer.save(o);
  out.write("model", m);
  out.write("ema", e);
  out.write("optimizer", o);
  // Serialised in memory, then written with checked writes: LibTorch's file writer reports a full
  // disk by throwing from its destructor, which ends the process.
  std::ostringstream bytes;
  out.save_to(bytes);
  write_file_atomic(path, bytes.str());
}

}  // namespace cdas
