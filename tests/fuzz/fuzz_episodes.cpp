// Fuzzes the episode-file reader and the training windows built on it. HDF5's own parser is
// libhdf5's to harden; what is fuzzed is what cdas reads from a well-formed HDF5 file. The input is
// a list of edits to a valid tiny file (two agents): attributes set to extreme or wrong values or
// removed, dataset elements set to out-of-range ids, NaN or Inf, datasets with a row or a dimension
// too few, or missing. The edited file is written, opened, and a batch of windows is drawn from it.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/config.h"
#include "datasets/episodes.h"
#include "datasets/generate.h"
#include "datasets/h5.h"
#include "datasets/windows.h"
#include "fuzz_util.h"
#include "sim/policy.h"
#include "policies/builtin.h"

namespace fs = std::filesystem;

namespace {

enum Kind { kI32, kF64, kF32, kU8 };
struct Dataset {
  std::string name;
  Kind kind;
  cdas::h5::Dims dims;
  std::vector<double> values;
};
struct Attr {
  std::string name;
  int kind;  // 0 int, 1 double, 2 string
  std::int64_t i = 0;
  double d = 0;
  std::string s;
};
struct Template {
  std::vector<Dataset> datasets;
  std::vector<Attr> attrs;
};

const Template& base() {
  static const Template t = [] {
    cdas::Config c = cdas::parse_config("grid: {rows: 3, cols: 3}\nsensing: {sigma: 0.2}\nteam: {agents: 2}\n", "fuzz");
    c.data.episodes = 3;
    c.data.steps = 5;
    c.data.label_samples = 4;
    c.threads = 1;
    cdas::PolicyRegistry r;
    cdas::register_search_policies(r);
    cdas::GenerateOptions o;
    o.out = (cdas::fuzz::scratch() / "base.h5").string();
    o.progress = false;
    cdas::generate_episodes(c, r, o);
    const cdas::h5::File f = cdas::h5::File::open_read(o.out);
    Template t;
    const std::pair<const char*, Kind> names[] = {
        {"action", kI32}, {"agent", kI32},    {"cells", kI32},     {"obs", kF64},       {"mean", kF32},
        {"var", kF32},    {"position", kI32}, {"travel_s", kF64},  {"sensing_s", kF64}, {"time_s", kF64},
        {"reward", kF32}, {"recovered", kU8}, {"targets", kI32},   {"action_table", kI32}, {"action_cells", kI32}};
    for (const auto& [name, kind] : names) {
      Dataset d{name, kind, f.dims(name), {}};
      switch (kind) {
        case kI32: for (auto v : f.read_all<std::int32_t>(name)) d.values.push_back(v); break;
        case kF64: for (auto v : f.read_all<double>(name)) d.values.push_back(v); break;
        case kF32: for (auto v : f.read_all<float>(name)) d.values.push_back(v); break;
        case kU8: for (auto v : f.read_all<std::uint8_t>(name)) d.values.push_back(v); break;
      }
      t.datasets.push_back(std::move(d));
    }
    for (const char* name : {"schema", "config", "label_sampler", "policy"}) t.attrs.push_back({name, 2, 0, 0, f.attr_string(name)});
    t.attrs.push_back({"sigma", 1, 0, f.attr_double("sigma"), ""});
    for (const char* name : {"schema_version", "seed", "grid_rows", "grid_cols", "fov_depth", "steps", "agents", "targets_k",
                             "max_cells", "episodes_total", "first_episode", "shard_index", "shard_count", "label_samples"})
      t.attrs.push_back({name, 0, f.attr_int(name), 0, ""});
    return t;
  }();
  return t;
}

double special(cdas::fuzz::ByteReader& in) {
  const double v[] = {std::nan(""), INFINITY, -INFINITY, 0.0, -1.0, 1e300, 1e-300, 2.5};
  return v[in.byte() % 8];
}

template <typename T>
void put(cdas::h5::File& f, const Dataset& d) {
  std::vector<T> v(d.values.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<T>(d.values[i]);
  f.create_dataset<T>(d.name, d.dims, 0);
  if (!d.dims.empty() && d.dims[0] > 0) f.write_rows(d.name, 0, d.dims[0], v.data());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Template t = base();
  cdas::fuzz::ByteReader in(data, size);
  for (int n = 0; n < 8 && !in.empty(); ++n) {
    const int op = in.byte() % 7;
    Attr& a = t.attrs[in.byte() % t.attrs.size()];
    Dataset& d = t.datasets[in.byte() % t.datasets.size()];
    switch (op) {
      case 0: a.i = in.interesting(); break;
      case 1: a.d = special(in); break;
      case 2: a.s = a.s.substr(0, in.byte() % (a.s.size() + 1)); break;
      case 3:
        if (!d.values.empty()) {
          const std::size_t i = in.u32() % d.values.size();
          d.values[i] = d.kind == kI32 ? static_cast<double>(static_cast<std::int32_t>(in.interesting()))
                        : d.kind == kU8 ? in.byte()
                                        : special(in);
        }
        break;
      case 4:  // one row fewer (values of the rows kept)
        if (!d.dims.empty() && d.dims[0] > 0) {
          const std::size_t per_row = d.values.size() / d.dims[0];
          d.dims[0] -= 1;
          d.values.resize(per_row * d.dims[0]);
        }
        break;
      case 5:  // the last dimension one smaller
        if (d.dims.size() > 1 && d.dims.back() > 1) {
          std::vector<double> v;
          const std::size_t last = d.dims.back();
          for (std::size_t i = 0; i < d.values.size(); ++i)
            if (i % last != last - 1) v.push_back(d.values[i]);
          d.values = v;
          d.dims.back() -= 1;
        }
        break;
      default: (in.byte() % 2 ? d.name : a.name) = "removed"; break;
    }
  }
  const std::string path = (cdas::fuzz::scratch() / "edited.h5").string();
  try {
    cdas::h5::File f = cdas::h5::File::create(path);
    for (const Attr& a : t.attrs) {
      if (a.name == "removed") continue;
      if (a.kind == 0) f.set_attr(a.name, a.i);
      else if (a.kind == 1) f.set_attr(a.name, a.d);
      else f.set_attr(a.name, a.s);
    }
    for (const Dataset& d : t.datasets) {
      if (d.name == "removed") continue;
      switch (d.kind) {
        case kI32: put<std::int32_t>(f, d); break;
        case kF64: put<double>(f, d); break;
        case kF32: put<float>(f, d); break;
        case kU8: put<std::uint8_t>(f, d); break;
      }
    }
    f.close();
  } catch (const std::runtime_error&) {
    return 0;  // an edit HDF5 itself cannot store (an empty chunked dataset): nothing to read
  }
  try {
    auto file = std::make_shared<const cdas::EpisodeFile>(cdas::EpisodeFile::open(path));
    std::vector<std::int64_t> all;
    for (std::int64_t e = 0; e < file->episodes(); ++e) all.push_back(e);
    const cdas::WindowIndex windows(file, all, cdas::WindowOptions{2, 0.9});
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < windows.size() && i < 4; ++i) idx.push_back(i);
    if (!idx.empty()) (void)windows.batch(idx, true);
  } catch (const std::runtime_error& e) {
    cdas::fuzz::rejected(e);
  }
  return 0;
}
