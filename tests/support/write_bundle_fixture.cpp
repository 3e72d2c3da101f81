// Writes a tiny seeded bundle and what numpy should read from it (shape, sum and first values of
// every tensor), for check_bundle.py: the BundleReadableWithNumpy test runs the two in turn.
// Usage: write_bundle_fixture DIR  (writes DIR/bundle_py and DIR/bundle_py.expected.json)
#include <torch/torch.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/files.h"
#include "models/bundle.h"
#include "models/safetensors.h"
#include "tiny_models.h"

using namespace cdas;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const fs::path root(argv[1]);
  fs::create_directories(root);
  const std::string bundle = (root / "bundle_py").string();
  torch::manual_seed(7);
  PlanModel m = make_model(test_util::tiny_spec("return", "gat", 8, 8, 4));
  m.module->eval();
  write_bundle(bundle, m, BundleSource{"tiny", 0, "{}"}, 5);
  nlohmann::ordered_json expected;
  auto describe = [&](const std::string& file, const std::string& name, torch::Tensor t) {
    const std::vector<int64_t> shape = t.sizes().vec();
    t = t.detach().to(torch::kFloat64).contiguous().flatten();
    std::vector<double> head;
    for (int64_t i = 0; i < std::min<int64_t>(4, t.numel()); ++i) head.push_back(t[i].item<double>());
    expected[file][name] = {{"shape", shape}, {"sum", t.sum().item<double>()}, {"head", head}};
  };
  for (const auto& p : m.module->named_parameters(true)) describe("model.safetensors", p.key(), p.value());
  for (const auto& b : m.module->named_buffers(true)) describe("model.safetensors", b.key(), b.value());
  for (const auto& [name, t] : read_safetensors(bundle + "/reference.safetensors").tensors)
    describe("reference.safetensors", name, t);
  write_file_atomic((root / "bundle_py.expected.json").string(), expected.dump(1));
  return fs::exists(bundle + "/model.json") ? 0 : 1;
}
