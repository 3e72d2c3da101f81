// Fuzzes the bundle loader (model.json + safetensors files). The input is model.json's text, then
// a line "#--edits", then bytes that edit the tensors of a valid tiny bundle (drop, rename,
// reshape, retype, NaN, extra tensors). The edited files are re-encoded with a fresh hash, so the
// loader's own checks past the hash are reached; damaged bytes are the safetensors target's part.
#include <torch/torch.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "models/bundle.h"
#include "models/safetensors.h"
#include "tiny_models.h"

namespace fs = std::filesystem;
using Tensors = std::vector<std::pair<std::string, torch::Tensor>>;

namespace {

struct Base {
  Tensors model, tables, reference;
  std::string model_bytes, tables_bytes, reference_bytes;  // as written by write_bundle
};

std::vector<Base> make_bases() {
  torch::manual_seed(0);
  std::vector<Base> bases;
  const cdas::ModelSpec specs[] = {cdas::test_util::tiny_spec("trajectory", "unet", 4, 4, 4),
                                   cdas::test_util::tiny_spec("distance", "gat", 4, 4, 4),
                                   cdas::test_util::tiny_spec("return", "unet", 4, 4, 4)};
  for (const auto& spec : specs) {
    const fs::path dir = cdas::fuzz::scratch() / ("base_" + spec.family);
    cdas::write_bundle(dir.string(), cdas::make_model(spec), cdas::BundleSource{});
    Base b;
    b.model = cdas::read_safetensors((dir / "model.safetensors").string()).tensors;
    b.tables = cdas::read_safetensors((dir / "tables.safetensors").string()).tensors;
    b.reference = cdas::read_safetensors((dir / "reference.safetensors").string()).tensors;
    b.model_bytes = cdas::fuzz::read_file(dir / "model.safetensors");
    b.tables_bytes = cdas::fuzz::read_file(dir / "tables.safetensors");
    b.reference_bytes = cdas::fuzz::read_file(dir / "reference.safetensors");
    bases.push_back(std::move(b));
  }
  return bases;
}

void edit(Tensors& ts, cdas::fuzz::ByteReader& in) {
  const int op = in.byte() % 7;
  if (op == 6) {  // an extra tensor
    ts.emplace_back("extra" + std::to_string(in.byte()), torch::zeros({in.byte() % 4 + 1}));
    return;
  }
  if (ts.empty()) return;
  const std::size_t i = in.byte() % ts.size();
  torch::Tensor& t = ts[i].second;
  switch (op) {
    case 0: ts.erase(ts.begin() + static_cast<std::ptrdiff_t>(i)); break;
    case 1: ts[i].first += static_cast<char>('a' + in.byte() % 26); break;
    case 2: t = t.reshape({-1}); break;
    case 3: t = t.numel() > 1 ? t.reshape({-1}).narrow(0, 0, t.numel() - 1).clone() : torch::zeros({2}); break;
    case 4: {
      const torch::ScalarType types[] = {torch::kInt32, torch::kFloat64, torch::kInt64, torch::kFloat32};
      t = t.to(types[in.byte() % 4]);
      break;
    }
    default:
      if (t.is_floating_point() && t.numel() > 0) {
        t = t.clone();
        const double values[] = {std::nan(""), INFINITY, -INFINITY, 1e30};
        t.reshape({-1})[static_cast<std::int64_t>(in.byte()) % t.numel()] = values[in.byte() % 4];
      }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<Base> bases = make_bases();
  const auto [json, edits] = cdas::fuzz::split_input(data, size, "#--edits");
  cdas::fuzz::ByteReader in(reinterpret_cast<const std::uint8_t*>(edits.data()), edits.size());
  const Base& base = bases[in.byte() % bases.size()];
  // Only the edited files are re-encoded; the others are written as the base's bytes.
  std::optional<Tensors> edited[3];
  for (int n = in.byte() % 4; n > 0; --n) {
    const int which = in.byte() % 3;
    if (!edited[which]) edited[which] = which == 0 ? base.model : which == 1 ? base.tables : base.reference;
    edit(*edited[which], in);
  }
  static const fs::path dir = [] {
    const fs::path d = cdas::fuzz::scratch() / "bundle";
    fs::create_directories(d);
    return d;
  }();
  cdas::fuzz::write_file(dir / "model.json", json);
  const std::string* bytes[3] = {&base.model_bytes, &base.tables_bytes, &base.reference_bytes};
  const char* names[3] = {"model.safetensors", "tables.safetensors", "reference.safetensors"};
  for (int i = 0; i < 3; ++i)
    cdas::fuzz::write_file(dir / names[i], edited[i] ? cdas::encode_safetensors(*edited[i]) : *bytes[i]);
  try {
    (void)cdas::bundle_reference_error(dir.string());  // loads, then runs the reference input
  } catch (const std::runtime_error& e) {
    cdas::fuzz::rejected(e);
  }
  return 0;
}
