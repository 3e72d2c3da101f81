// Export bundles and the safetensors format: round trips, the reference output, corrupt files
// and mismatched bundles (support/write_bundle_fixture.cpp writes one for check_bundle.py).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <tuple>

#include "config/config.h"
#include "core/files.h"
#include "core/limits.h"
#include "models/bundle.h"
#include "models/safetensors.h"
#include "planner/diffusion_planner.h"
#include "tiny_models.h"
#include "models/checkpoint.h"

using namespace cdas;
namespace fs = std::filesystem;

namespace {

std::string fresh_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("cdas_test_bundle_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p.string();
}

PlanModel seeded_model(const ModelSpec& spec) {
  torch::manual_seed(7);
  PlanModel m = make_model(spec);
  m.module->eval();
  return m;
}

std::string expect_throw(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception";
  return "";
}

}  // namespace

TEST(Safetensors, RoundTripKeepsNamesShapesDtypesAndValues) {
  const auto a = torch::randn({3, 5}), b = torch::arange(7, torch::kInt32), c = torch::rand({2, 1, 4}, torch::kFloat64);
  const std::string bytes = encode_safetensors({{"w.a", a}, {"b", b}, {"c", c}}, {{"k", "v"}});
  uint64_t n = 0;
  for (int i = 0; i < 8; ++i) n |= static_cast<uint64_t>(static_cast<unsigned char>(bytes[static_cast<size_t>(i)])) << (8 * i);
  EXPECT_EQ(n % 8, 0u);  // data buffer 8-byte aligned
  const auto f = decode_safetensors(bytes, "mem");
  ASSERT_EQ(f.tensors.size(), 3u);
  EXPECT_EQ(f.tensors[0].first, "w.a");
  EXPECT_TRUE(torch::equal(f.at("w.a"), a));
  EXPECT_TRUE(torch::equal(f.at("b"), b));
  EXPECT_EQ(f.at("c").scalar_type(), torch::kFloat64);
  EXPECT_TRUE(torch::equal(f.at("c"), c));
  EXPECT_EQ(f.metadata.at("k"), "v");
}

TEST(Safetensors, CorruptBytesAreNamed) {
  const std::string good = encode_safetensors({{"x", torch::ones({4})}});
  EXPECT_NE(expect_throw([&] { decode_safetensors(good.substr(0, good.size() - 3), "f.safetensors"); })
                .find("f.safetensors: corrupt safetensors file"),
            std::string::npos);
  std::string flipped = good;
  flipped[flipped.size() - 2] ^= 0x40;
  EXPECT_NE(expect_throw([&] { decode_safetensors(flipped, "f"); }).find("hash"), std::string::npos);
  EXPECT_NE(expect_throw([&] { decode_safetensors("abc", "f"); }).find("shorter than"), std::string::npos);
  std::string bad_len = good;
  bad_len[5] = 0x7f;
  EXPECT_NE(expect_throw([&] { decode_safetensors(bad_len, "f"); }).find("exceeds the file size"), std::string::npos);
}

TEST(Bundle, ExportReloadReproducesTheReferenceAndTheModel) {
  for (const auto& [family, arch] : {std::pair<std::string, std::string>{"trajectory", "unet"}, {"return", "gat"},
                                     {"return", "unet"}, {"distance", "gat"}}) {
    const auto spec = test_util::tiny_spec(family, arch, 8, 8, 4);
    const PlanModel m = seeded_model(spec);
    const std::string dir = fresh_dir(family + arch);
    write_bundle(dir, m, BundleSource{"none", 3, "{}"}, 11);
    EXPECT_TRUE(is_bundle(dir));
    EXPECT_LT(bundle_reference_error(dir), 1e-6) << family << "/" << arch;
    const PlanModel back = load_model(dir, family);  // load_model takes bundles too
    EXPECT_EQ(back.spec, spec);
    torch::NoGradGuard g;
    auto s = torch::rand({3, 2, 8, 8}), x = torch::randn({3, 4, 8, 8}), t = torch::full({3}, 5.0f);
    EXPECT_TRUE(torch::allclose(m.forward(s, x, t), back.forward(s, x, t), 1e-6, 1e-6)) << family << "/" << arch;
    fs::remove_all(dir);
  }
}

TEST(Bundle, CorruptOrMismatchedBundlesSaySo) {
  const PlanModel m = seeded_model(test_util::tiny_spec("return", "gat", 8, 8, 4));
  const std::string dir = fresh_dir("corrupt");
  write_bundle(dir, m, BundleSource{});
  EXPECT_NE(expect_throw([&] { load_model(dir, "trajectory"); }).find("holds a 'return' model, expected a 'trajectory'"),
            std::string::npos);
  // Another grid: the planner refuses it and names both grids.
  const std::string traj = fresh_dir("traj8x8");
  write_bundle(traj, seeded_model(test_util::tiny_spec("trajectory", "unet", 8, 8, 4)), BundleSource{});
  Config c;
  c.grid.rows = 1;
  c.grid.cols = 16;
  c.planner.trajectory = traj;
  const std::string grid_msg = expect_throw([&] { load_planner_models(c, false); });
  EXPECT_NE(grid_msg.find("'" + traj + "' is for a 8x8 grid, the config has 1x16"), std::string::npos) << grid_msg;
  fs::remove_all(traj);
  // Truncated weights.
  const std::string w = (fs::path(dir) / "model.safetensors").string();
  const std::string bytes = read_file(w);
  write_file_atomic(w, bytes.substr(0, bytes.size() / 2));
  const std::string msg = expect_throw([&] { load_model(dir, ""); });
  EXPECT_NE(msg.find("model.safetensors: corrupt safetensors file"), std::string::npos) << msg;
  // A bundle of another architecture: weights of a wider model.
  write_file_atomic(w, encode_safetensors({{"input.weight", torch::zeros({3, 3})}}));
  EXPECT_NE(expect_throw([&] { load_model(dir, ""); }).find("bundle '" + dir + "'"), std::string::npos);
  write_file_atomic((fs::path(dir) / "model.json").string(), "{not json");
  EXPECT_NE(expect_throw([&] { load_model(dir, ""); }).find("model.json is not valid JSON"), std::string::npos);
  // Found by fuzz_bundle: JSON that is not an object, or a format that is not a string, escaped as
  // a raw nlohmann type_error.
  for (const char* json : {"1\n", "{\"format\": 7}"}) {
    write_file_atomic((fs::path(dir) / "model.json").string(), json);
    const std::string e = expect_throw([&] { load_model(dir, ""); });
    EXPECT_NE(e.find("model.json is not a cdas.bundle/1 bundle"), std::string::npos) << e;
  }
  fs::remove_all(dir);
}

TEST(Safetensors, HashIsFnv1a64) {
  // The FNV-1a 64-bit hash of no bytes is its offset basis 14695981039346656037; the hash of the
  // bytes 61 00 00 00 (one little-endian int32 97) computed by the published algorithm.
  EXPECT_EQ(decode_safetensors(encode_safetensors({}), "f").metadata.at("fnv1a64"), "14695981039346656037");
  const auto one = decode_safetensors(encode_safetensors({{"x", torch::tensor({97}, torch::kInt32)}}), "f");
  EXPECT_EQ(one.metadata.at("fnv1a64"), "12430017993500518788");
}

TEST(Bundle, CraftedSpecsWeightsAndDtypesAreRefused) {
  const PlanModel m = seeded_model(test_util::tiny_spec("return", "gat", 8, 8, 4));
  const std::string dir = fresh_dir("crafted");
  write_bundle(dir, m, BundleSource{});
  const std::string json_path = (fs::path(dir) / "model.json").string();
  const std::string good_json = read_file(json_path);
  for (const auto& [key, value, name] : {std::tuple<const char*, int, const char*>{"heads", 0, "gat.heads"},
                                         {"layers", 100000, "gat.layers"}}) {
    auto j = nlohmann::json::parse(good_json);
    j["spec"]["gat"][key] = value;
    write_file_atomic(json_path, j.dump());
    const std::string e = expect_throw([&] { load_model(dir, ""); });
    EXPECT_NE(e.find("spec key '" + std::string(name) + "'"), std::string::npos) << e;
  }
  // Found by fuzz_bundle: a float where an integer belongs (4e51) was converted with undefined
  // behaviour; it is refused by name.
  for (const nlohmann::json& value : {nlohmann::json(4.1e51), nlohmann::json(2.5), nlohmann::json("8")}) {
    auto j = nlohmann::json::parse(good_json);
    j["spec"]["gat"]["dim"] = value;
    write_file_atomic(json_path, j.dump());
    const std::string e = expect_throw([&] { load_model(dir, ""); });
    EXPECT_NE(e.find("spec key 'gat.dim': expected an integer"), std::string::npos) << e;
  }
  write_file_atomic(json_path, good_json);
  const std::string w = (fs::path(dir) / "model.safetensors").string();
  const SafetensorsFile weights = read_safetensors(w);
  auto rewrite = [&](const std::function<torch::Tensor(const torch::Tensor&)>& change) {
    std::vector<std::pair<std::string, torch::Tensor>> ts;
    for (size_t k = 0; k < weights.tensors.size(); ++k)
      ts.emplace_back(weights.tensors[k].first, k == 0 ? change(weights.tensors[k].second) : weights.tensors[k].second);
    write_file_atomic(w, encode_safetensors(ts, {{"format", weights.metadata.at("format")}}));
  };
  rewrite([](const torch::Tensor& t) {
    auto c = t.clone();
    c.view(-1)[0] = std::numeric_limits<float>::quiet_NaN();
    return c;
  });
  EXPECT_NE(expect_throw([&] { load_model(dir, ""); }).find("holds NaN or Inf"), std::string::npos);
  rewrite([](const torch::Tensor& t) { return t.to(torch::kInt32); });  // relabelled F32 -> I32
  EXPECT_NE(expect_throw([&] { load_model(dir, ""); }).find("has dtype"), std::string::npos);
  // Without its hash the file is not taken on trust.
  std::vector<std::pair<std::string, torch::Tensor>> plain(weights.tensors.begin(), weights.tensors.end());
  const std::string with_hash = encode_safetensors(plain, {});
  // Strip the hash: re-encode the header by hand without __metadata__.
  std::uint64_t n = 0;
  for (int i = 0; i < 8; ++i) n |= static_cast<std::uint64_t>(static_cast<unsigned char>(with_hash[static_cast<size_t>(i)])) << (8 * i);
  auto header = nlohmann::ordered_json::parse(with_hash.substr(8, n));
  header.erase("__metadata__");
  std::string h = header.dump();
  h.append((8 - h.size() % 8) % 8, ' ');
  std::string out(8, '\0');
  for (int i = 0; i < 8; ++i) out[static_cast<size_t>(i)] = static_cast<char>((h.size() >> (8 * i)) & 0xff);
  write_file_atomic(w, out + h + with_hash.substr(8 + n));
  EXPECT_NE(expect_throw([&] { load_model(dir, ""); }).find("has no fnv1a64 hash"), std::string::npos);
  fs::remove_all(dir);
}

// A spec whose model could not fit in its weights file, or in limits.max_memory_mb, is refused
// before the model is built (a crafted "unet.width: 4096" would otherwise allocate gigabytes).
TEST(Bundle, SpecsBiggerThanTheirWeightsOrTheBudgetAreRefusedUnbuilt) {
  const PlanModel m = seeded_model(test_util::tiny_spec("trajectory", "unet", 4, 4, 4));
  const std::string dir = fresh_dir("oversized");
  write_bundle(dir, m, BundleSource{});
  const std::string json_path = (fs::path(dir) / "model.json").string();
  auto j = nlohmann::json::parse(read_file(json_path));
  j["spec"]["unet"]["width"] = 4096;
  write_file_atomic(json_path, j.dump());
  const std::string e = expect_throw([&] { load_model(dir, ""); });
  EXPECT_NE(e.find("model.json's spec needs at least"), std::string::npos) << e;
  EXPECT_NE(e.find("model.safetensors holds only"), std::string::npos) << e;

  ModelSpec big = test_util::tiny_spec("trajectory", "unet", 4, 4, 4);
  big.unet.width = 4096;
  const std::int64_t before = max_memory_mb();
  set_max_memory_mb(64);
  const std::string budget = expect_throw([&] { make_model(big); });
  set_max_memory_mb(before);
  EXPECT_NE(budget.find("limits.max_memory_mb = 64"), std::string::npos) << budget;
  EXPECT_NE(budget.find("a trajectory model (unet) on a 4x4 grid"), std::string::npos) << budget;
  fs::remove_all(dir);
}

TEST(Bundle, ExportNeverReplacesWhatIsNotABundle) {
  const PlanModel m = seeded_model(test_util::tiny_spec("distance", "gat", 8, 8, 4));
  const std::string dir = fresh_dir("target");
  make_dirs(dir);
  write_file_atomic(dir + "/notes.txt", "mine");
  EXPECT_NE(expect_throw([&] { write_bundle(dir, m, BundleSource{}); }).find("is not a bundle"), std::string::npos);
  EXPECT_EQ(read_file(dir + "/notes.txt"), "mine");
  EXPECT_NE(expect_throw([&] { write_bundle(dir + "/notes.txt", m, BundleSource{}); }).find("is a file"), std::string::npos);
  EXPECT_EQ(read_file(dir + "/notes.txt"), "mine");
  // An earlier bundle is replaced; the leftovers of a killed export (pid no longer running) go.
  const std::string out = dir + "/bundle";
  make_dirs(out + ".tmp.999999999");
  write_bundle(out, m, BundleSource{});  // this process's first write of `out` clears them
  EXPECT_TRUE(is_bundle(out));
  EXPECT_FALSE(fs::exists(out + ".tmp.999999999"));
  write_bundle(out, m, BundleSource{});
  EXPECT_TRUE(is_bundle(out));
  // A swap killed after moving the old bundle aside: the next run puts it back before writing.
  fs::rename(out, out + ".old.999999999");
  EXPECT_EQ(clean_stale_siblings(out), 1);
  EXPECT_TRUE(is_bundle(out));
  fs::remove_all(dir);
}

