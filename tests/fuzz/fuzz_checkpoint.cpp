// Fuzzes the checkpoint loader. LibTorch's archive (a zip of pickles) is LibTorch's to parse; what
// is fuzzed is what cdas reads from it. The input is the 'spec' JSON text, then a line "#--edits",
// then bytes that build the rest of the archive from a valid tiny run: the format tag, step and
// world of any IValue type, missing keys, and model / EMA / optimizer states with tensors dropped,
// renamed, reshaped, retyped or NaN. It then reads the meta, loads the model for inference, and
// loads the run for --resume.
#include <torch/torch.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "tiny_models.h"
#include "models/checkpoint.h"

namespace fs = std::filesystem;

namespace {

struct Run {
  cdas::PlanModel model, ema;
  std::unique_ptr<torch::optim::AdamW> optimizer;
};

std::vector<Run>& runs() {
  static std::vector<Run> r = [] {
    torch::manual_seed(0);
    std::vector<Run> out;
    for (const auto& spec : {cdas::test_util::tiny_spec("trajectory", "unet", 4, 4, 4),
                             cdas::test_util::tiny_spec("distance", "gat", 4, 4, 4)}) {
      Run run{cdas::make_model(spec), cdas::make_model(spec), nullptr};
      run.optimizer = std::make_unique<torch::optim::AdamW>(run.model.module->parameters(), torch::optim::AdamWOptions(1e-3));
      // One step, so the optimizer state holds moment tensors.
      auto loss = torch::zeros({});
      for (auto& p : run.model.module->parameters()) loss = loss + p.sum();
      loss.backward();
      run.optimizer->step();
      out.push_back(std::move(run));
    }
    return out;
  }();
  return r;
}

c10::IValue any_value(cdas::fuzz::ByteReader& in, c10::IValue good) {
  switch (in.byte() % 5) {
    case 0: return c10::IValue(in.interesting());
    case 1: return c10::IValue(std::string("x") + std::to_string(in.byte()));
    case 2: return c10::IValue(1.5);
    case 3: return c10::IValue(torch::zeros({2}));
    default: return good;
  }
}

// write_state of trainers/checkpoint.cpp, with edits.
void write_state(torch::serialize::OutputArchive& out, const torch::nn::Module& m, cdas::fuzz::ByteReader& in, bool edit) {
  std::vector<std::pair<std::string, torch::Tensor>> ts;
  std::vector<bool> buffer;
  // Not cloned: the one edit that writes into a tensor clones it first.
  for (const auto& p : m.named_parameters(true)) ts.emplace_back(p.key(), p.value().detach()), buffer.push_back(false);
  for (const auto& b : m.named_buffers(true)) ts.emplace_back(b.key(), b.value().detach()), buffer.push_back(true);
  bool names_as_tensor = false;
  for (int n = edit ? in.byte() % 4 : 0; n > 0 && !ts.empty(); --n) {
    const std::size_t i = in.byte() % ts.size();
    torch::Tensor& t = ts[i].second;
    switch (in.byte() % 7) {
      case 0: ts[i].first += "x"; break;
      case 1: t = t.reshape({-1}); break;
      case 2: t = t.to(in.byte() % 2 ? torch::kInt32 : torch::kFloat64); break;
      case 3:
        if (t.numel() > 0 && t.is_floating_point()) {
          t = t.clone();
          t.reshape({-1})[0] = in.byte() % 2 ? std::nan("") : INFINITY;
        }
        break;
      case 4: ts[i].first.clear(); break;
      case 5: names_as_tensor = true; break;
      default: t = torch::zeros({0}); break;
    }
  }
  std::string names;
  const std::size_t drop = edit && in.byte() % 4 == 0 ? in.byte() % (ts.size() + 1) : ts.size();
  for (std::size_t i = 0; i < ts.size(); ++i) {
    names += ts[i].first + "\n";
    if (i != drop) out.write("t" + std::to_string(i), ts[i].second, buffer[i]);
  }
  if (names_as_tensor) out.write("names", torch::zeros({1}));
  else out.write("names", c10::IValue(names));
}

Run fresh_run(const cdas::ModelSpec& spec) {
  Run fresh{cdas::make_model(spec), cdas::make_model(spec), nullptr};
  fresh.optimizer = std::make_unique<torch::optim::AdamW>(fresh.model.module->parameters(), torch::optim::AdamWOptions(1e-3));
  return fresh;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [spec_json, edits] = cdas::fuzz::split_input(data, size, "#--edits");
  cdas::fuzz::ByteReader in(reinterpret_cast<const std::uint8_t*>(edits.data()), edits.size());
  const std::size_t base = in.byte() % runs().size();
  Run& run = runs()[base];
  const std::uint8_t missing = in.byte();  // bit k: leave out key k
  const bool edit_model = in.byte() % 2, edit_ema = in.byte() % 2;

  torch::serialize::OutputArchive out;
  if (!(missing & 1)) out.write("format", any_value(in, c10::IValue(std::string("cdas.checkpoint/1"))));
  if (!(missing & 2)) out.write("spec", c10::IValue(spec_json));
  if (!(missing & 4)) out.write("config", any_value(in, c10::IValue(std::string("{}"))));
  if (!(missing & 8)) out.write("dataset", c10::IValue(std::string("{}")));
  if (!(missing & 16)) out.write("step", any_value(in, c10::IValue(std::int64_t(1))));
  if (in.byte() % 2) out.write("world", any_value(in, c10::IValue(std::int64_t(2))));
  torch::serialize::OutputArchive m, e, o;
  write_state(m, *run.model.module, in, edit_model);
  write_state(e, *run.ema.module, in, edit_ema);
  if (in.byte() % 4) run.optimizer->save(o);
  if (!(missing & 32)) out.write("model", m);
  if (!(missing & 64)) out.write("ema", e);
  if (!(missing & 128)) out.write("optimizer", o);
  const fs::path path = cdas::fuzz::scratch() / "checkpoint.pt";
  out.save_to(path.string());

  try {
    const cdas::CheckpointMeta meta = cdas::read_checkpoint_meta(path.string());
    const cdas::PlanModel loaded = cdas::load_model(path.string(), "");
    (void)loaded;
    Run fresh = fresh_run(run.model.spec);  // what --resume loads into
    cdas::load_checkpoint(path.string(), meta.spec.family, fresh.model, &fresh.ema, fresh.optimizer.get());
  } catch (const std::runtime_error& e) {
    cdas::fuzz::rejected(e);
  }
  return 0;
}
