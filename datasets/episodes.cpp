#include "datasets/episodes.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "core/build_info.h"
#include "core/errors.h"
#include "core/limits.h"
#include "datasets/data_config.h"
#include "core/files.h"
#include "datasets/h5.h"

namespace cdas {

void EpisodeRecord::resize(const EpisodeShape& s) {
  const size_t T = static_cast<size_t>(s.steps), Q = static_cast<size_t>(s.max_cells),
               n = static_cast<size_t>(s.cells());
  action.assign(T * 4, 0);
  agent.assign(T, 0);
  cells.assign(T * Q, -1);
  obs.assign(T * Q, 0.0);
  mean.assign((T + 1) * n, 0.0f);
  var.assign((T + 1) * n, 0.0f);
  position.assign(T + 1, 0);
  travel_s.assign(T, 0.0);
  sensing_s.assign(T, 0.0);
  time_s.assign(T, 0.0);
  reward.assign(T, 0.0f);
  recovered.assign(T + 1, 0);
  targets.assign(static_cast<size_t>(s.targets), 0);
}

namespace {

struct Field {
  const char* name;
  int kind;  // 0 int32, 1 float64, 2 float32, 3 uint8
  h5::Dims (*dims)(const EpisodeShape&);  // per-episode dims
};

h5::Dims d_t4(const EpisodeShape& s) { return {hsize_t(s.steps), 4}; }
h5::Dims d_t(const EpisodeShape& s) { return {hsize_t(s.steps)}; }
h5::Dims d_tq(const EpisodeShape& s) { return {hsize_t(s.steps), hsize_t(s.max_cells)}; }
h5::Dims d_t1n(const EpisodeShape& s) { return {hsize_t(s.steps) + 1, hsize_t(s.cells())}; }
h5::Dims d_t1(const EpisodeShape& s) { return {hsize_t(s.steps) + 1}; }
h5::Dims d_k(const EpisodeShape& s) { return {hsize_t(s.targets)}; }

const Field kFields[] = {
    {"action", 0, d_t4},    {"agent", 0, d_t},       {"cells", 0, d_tq},       {"obs", 1, d_tq},
    {"mean", 2, d_t1n},     {"var", 2, d_t1n},       {"position", 0, d_t1},    {"travel_s", 1, d_t},
    {"sensing_s", 1, d_t},  {"time_s", 1, d_t},      {"reward", 2, d_t},       {"recovered", 3, d_t1},
    {"targets", 0, d_k},
};

// Calls f(name, a.field, b.field) for every field of two records (b may be the same as a).
template <typename F>
void for_each_field2(EpisodeRecord& a, EpisodeRecord& b, F f) {
  f("action", a.action, b.action);
  f("agent", a.agent, b.agent);
  f("cells", a.cells, b.cells);
  f("obs", a.obs, b.obs);
  f("mean", a.mean, b.mean);
  f("var", a.var, b.var);
  f("position", a.position, b.position);
  f("travel_s", a.travel_s, b.travel_s);
  f("sensing_s", a.sensing_s, b.sensing_s);
  f("time_s", a.time_s, b.time_s);
  f("reward", a.reward, b.reward);
  f("recovered", a.recovered, b.recovered);
  f("targets", a.targets, b.targets);
}

template <typename F>
void for_each_field(EpisodeRecord& r, F f) {
  for_each_field2(r, r, [&](const char* name, auto& v, auto&) { f(name, v); });
}

void write_info(h5::File& f, const EpisodeFileInfo& i) {
  f.set_attr("schema", std::string(kEpisodeSchema));
  f.set_attr("schema_version", kEpisodeSchemaVersion);
  f.set_attr("config", i.config_yaml);
  f.set_attr("provenance", build_info_json());
  f.set_attr("seed", i.seed);
  f.set_attr("grid_rows", std::int64_t(i.shape.rows));
  f.set_attr("grid_cols", std::int64_t(i.shape.cols));
  f.set_attr("fov_depth", std::int64_t(i.fov_depth));
  f.set_attr("sigma", i.sigma);
  f.set_attr("steps", std::int64_t(i.shape.steps));
  f.set_attr("agents", std::int64_t(i.agents));
  f.set_attr("targets_k", std::int64_t(i.shape.targets));
  f.set_attr("max_cells", std::int64_t(i.shape.max_cells));
  f.set_attr("episodes_total", i.episodes_total);
  f.set_attr("first_episode", i.first_episode);
  f.set_attr("shard_index", std::int64_t(i.shard_index));
  f.set_attr("shard_count", std::int64_t(i.shard_count));
  f.set_attr("label_samples", std::int64_t(i.label_samples));
  f.set_attr("label_sampler", i.label_sampler);
  f.set_attr("policy", i.policy);
  if (!i.selection.empty()) f.set_attr("selection", i.selection);
}

}  // namespace

struct EpisodeWriter::Impl {
  AtomicPath path;
  h5::File file;
  EpisodeFileInfo info;
  explicit Impl(const std::string& p) : path(p), file(h5::File::create(path.tmp())) {}
};

EpisodeWriter::EpisodeWriter(const std::string& path, const EpisodeFileInfo& info, const ActionTable& actions)
    : impl_(new Impl(path)) {
  impl_->info = info;
  h5::File& f = impl_->file;
  write_info(f, info);
  const EpisodeShape& s = info.shape;
  for (const Field& fd : kFields) {
    h5::Dims dims = fd.dims(s);
    dims.insert(dims.begin(), hsize_t(info.episodes));
    switch (fd.kind) {
      case 0: f.create_dataset<std::int32_t>(fd.name, dims); break;
      case 1: f.create_dataset<double>(fd.name, dims); break;
      case 2: f.create_dataset<float>(fd.name, dims); break;
      default: f.create_dataset<std::uint8_t>(fd.name, dims); break;
    }
  }
  const int A = actions.size(), Q = s.max_cells;
  std::vector<std::int32_t> table(static_cast<size_t>(A) * 3), cells(static_cast<size_t>(A) * Q, -1);
  for (int a = 0; a < A; ++a) {
    const auto& act = actions.action(a);
    table[static_cast<size_t>(a) * 3 + 0] = actions.grid().row(act.cell);
    table[static_cast<size_t>(a) * 3 + 1] = actions.grid().col(act.cell);
    table[static_cast<size_t>(a) * 3 + 2] = act.dir;
    const CellSpan cs = actions.cells(a);
    for (int k = 0; k < cs.size; ++k) cells[static_cast<size_t>(a) * Q + static_cast<size_t>(k)] = cs[k];
  }
  f.create_dataset<std::int32_t>("action_table", {hsize_t(A), 3}, 0);
  f.write_rows("action_table", 0, hsize_t(A), table.data());
  f.create_dataset<std::int32_t>("action_cells", {hsize_t(A), hsize_t(Q)}, 0);
  f.write_rows("action_cells", 0, hsize_t(A), cells.data());
}

EpisodeWriter::~EpisodeWriter() { delete impl_; }

void EpisodeWriter::write(std::int64_t index, const EpisodeRecord& e) {
  h5::File& f = impl_->file;
  for_each_field(const_cast<EpisodeRecord&>(e), [&](const char* name, auto& v) {
    f.write_rows(name, hsize_t(index), 1, v.data());
  });
}

void EpisodeWriter::commit() {
  impl_->file.flush();
  impl_->file.close();  // close before the rename
  impl_->path.commit();
}

namespace {

// Every index a reader uses to address a table or the grid, and every value a trainer learns
// from, checked once on open: a crafted file fails here with the dataset and place named,
// instead of reading out of bounds or training on NaN later.
template <class Bad>
void check_contents(const EpisodeFile& ef, const ActionTable& actions, Bad bad) {
  const EpisodeShape& s = ef.shape();
  const EpisodeRecord& d = ef.all();
  const std::int64_t n = s.cells();
  const int agents = std::max(1, ef.info().agents);
  auto at = [&](const char* name, size_t flat, size_t per_episode) {
    return "dataset '" + std::string(name) + "' at episode " + std::to_string(flat / per_episode) + ", index " +
           std::to_string(flat % per_episode);
  };
  const size_t T = static_cast<size_t>(s.steps);
  for (size_t k = 0; k < d.action.size() / 4; ++k) {
    const int id = d.action[k * 4 + 3];
    if (id < 0 || id >= actions.size())
      throw bad(at("action", k, T) + ": action id " + std::to_string(id) + ", expected 0.." +
                std::to_string(actions.size() - 1));
    const auto& act = actions.action(id);
    if (d.action[k * 4] != actions.grid().row(act.cell) || d.action[k * 4 + 1] != actions.grid().col(act.cell) ||
        d.action[k * 4 + 2] != act.dir)
      throw bad(at("action", k, T) + ": row, col, dir do not match action id " + std::to_string(id));
  }
  for (size_t k = 0; k < d.agent.size(); ++k)
    if (d.agent[k] < 0 || d.agent[k] >= agents)
      throw bad(at("agent", k, T) + ": agent " + std::to_string(d.agent[k]) + ", expected 0.." + std::to_string(agents - 1));
  for (size_t k = 0; k < d.position.size(); ++k)
    if (d.position[k] < 0 || d.position[k] >= n)
      throw bad(at("position", k, T + 1) + ": cell " + std::to_string(d.position[k]) + ", expected 0.." + std::to_string(n - 1));
  for (size_t k = 0; k < d.cells.size(); ++k)
    if (d.cells[k] < -1 || d.cells[k] >= n)
      throw bad(at("cells", k, T * size_t(s.max_cells)) + ": cell " + std::to_string(d.cells[k]) + ", expected -1.." +
                std::to_string(n - 1));
  for (size_t k = 0; k < d.targets.size(); ++k)
    if (d.targets[k] < 0 || d.targets[k] >= n)
      throw bad(at("targets", k, size_t(s.targets)) + ": cell " + std::to_string(d.targets[k]) + ", expected 0.." +
                std::to_string(n - 1));
  auto finite = [&](const char* name, const auto& v, size_t per_episode, bool nonnegative) {
    for (size_t k = 0; k < v.size(); ++k)
      if (!std::isfinite(static_cast<double>(v[k])) || (nonnegative && v[k] < 0))
        throw bad(at(name, k, per_episode) + ": value " + std::to_string(static_cast<double>(v[k])) + ", expected a finite" +
                  (nonnegative ? " non-negative" : "") + " number");
  };
  finite("reward", d.reward, T, false);
  finite("mean", d.mean, (T + 1) * size_t(n), false);
  finite("var", d.var, (T + 1) * size_t(n), true);
  finite("obs", d.obs, T * size_t(s.max_cells), false);
  finite("travel_s", d.travel_s, T, true);
  finite("sensing_s", d.sensing_s, T, true);
  finite("time_s", d.time_s, T, true);
}

}  // namespace

namespace {

EpisodeFileInfo read_info(const h5::File& f) {
  EpisodeFileInfo i;
  i.config_yaml = f.attr_string("config");
  i.seed = f.attr_int("seed");
  i.shape.rows = static_cast<int>(f.attr_int("grid_rows"));
  i.shape.cols = static_cast<int>(f.attr_int("grid_cols"));
  i.fov_depth = static_cast<int>(f.attr_int("fov_depth"));
  i.sigma = f.attr_double("sigma");
  i.shape.steps = static_cast<int>(f.attr_int("steps"));
  i.agents = static_cast<int>(f.attr_int("agents"));
  i.shape.targets = static_cast<int>(f.attr_int("targets_k"));
  i.shape.max_cells = static_cast<int>(f.attr_int("max_cells"));
  i.episodes_total = f.attr_int("episodes_total");
  i.first_episode = f.attr_int("first_episode");
  i.shard_index = static_cast<int>(f.attr_int("shard_index"));
  i.shard_count = static_cast<int>(f.attr_int("shard_count"));
  i.label_samples = static_cast<int>(f.attr_int("label_samples"));
  i.label_sampler = f.attr_string("label_sampler");
  i.policy = f.attr_string("policy");
  if (f.has_attr("selection")) i.selection = f.attr_string("selection");
  return i;
}

}  // namespace

EpisodeFile EpisodeFile::open(const std::string& path) {
  EpisodeFile ef;
  ef.path_ = path;
  h5::File f = h5::File::open_read(path);
  auto bad = [&](const std::string& what) -> InputError {
    return InputError("episode file '" + path + "': " + what);
  };
  if (!f.has_attr("schema") || f.attr_string("schema") != kEpisodeSchema)
    throw bad("not a cdas episode file (attribute 'schema' is not '" + std::string(kEpisodeSchema) + "')");
  const std::int64_t version = f.attr_int("schema_version");
  if (version != kEpisodeSchemaVersion)
    throw bad("schema version " + std::to_string(version) + ", this build reads version " +
              std::to_string(kEpisodeSchemaVersion) + "; regenerate it with cdas generate");
  EpisodeFileInfo& i = ef.info_;
  i = read_info(f);
  if (i.shape.rows < 1 || i.shape.cols < 1 || i.shape.steps < 1 || i.shape.max_cells < 1 || i.agents < 1 ||
      i.shape.targets < 1 || i.shape.rows > 1024 || i.shape.cols > 1024 || i.fov_depth < 1 || i.fov_depth > 64 ||
      i.shape.rows * i.shape.cols > 65536 || i.agents > 1024 || i.shape.targets > i.shape.rows * i.shape.cols)
    throw bad("invalid shape attributes (grid_rows, grid_cols at most 1024 and 65536 cells, fov_depth in [1, 64], "
              "agents in [1, 1024], targets_k in [1, cells], steps and max_cells at least 1)");
  {  // enumerating the actions costs up to 4 x cells x fov_depth^2: bounded by what the file holds,
     // whose action table has one row per action, between one and four per cell
    const h5::Dims table_dims = f.dims("action_table"), cells_dims = f.dims("action_cells");
    double held = 1;
    for (hsize_t d : cells_dims) held *= static_cast<double>(d);
    const double cells = double(i.shape.rows) * i.shape.cols;
    const double work = 4.0 * cells * double(i.fov_depth) * i.fov_depth;
    if (table_dims.size() != 2 || cells_dims.size() != 2 || double(table_dims[0]) < cells ||
        double(table_dims[0]) > 4.0 * cells || work > 64.0 * held + 1e6)
      throw bad("grid_rows x grid_cols = " + std::to_string(i.shape.rows) + "x" + std::to_string(i.shape.cols) +
                " with fov_depth " + std::to_string(i.fov_depth) + " does not fit the action_table " +
                h5::dims_string(table_dims) + " and action_cells " + h5::dims_string(cells_dims) + " of the file");
  }
  const h5::Dims action_dims = f.dims("action");
  if (action_dims.empty()) throw bad("dataset 'action' is a scalar, expected [episodes, steps, 4]");
  i.episodes = static_cast<std::int64_t>(action_dims[0]);
  double bytes = 0;  // what loading every dataset takes, checked before any is read
  for (const Field& fd : kFields) {
    h5::Dims want = fd.dims(i.shape);
    want.insert(want.begin(), hsize_t(i.episodes));
    const h5::Dims got = f.dims(fd.name);
    if (got != want)
      throw bad("dataset '" + std::string(fd.name) + "' has shape " + h5::dims_string(got) + ", expected " +
                h5::dims_string(want));
    double elements = 1;
    for (hsize_t d : got) elements *= static_cast<double>(d);
    bytes += elements * (fd.kind == 1 ? 8 : fd.kind == 3 ? 1 : 4);
  }
  check_memory(bytes, "episode file '" + path + "' (" + std::to_string(i.episodes) + " episodes of " +
                          std::to_string(i.shape.steps) + " steps on " + std::to_string(i.shape.rows) + "x" +
                          std::to_string(i.shape.cols) + ")",
               "train on fewer episodes: cdas generate --shard, or a smaller data.episodes");
  const ActionTable actions(Grid{i.shape.rows, i.shape.cols}, i.fov_depth);
  if (actions.max_cells() != i.shape.max_cells) throw bad("max_cells does not match the grid and fov_depth");
  const h5::Dims adims = f.dims("action_table");
  if (adims != h5::Dims{hsize_t(actions.size()), 3})
    throw bad("action_table has shape " + h5::dims_string(adims) + ", expected [" + std::to_string(actions.size()) +
              ", 3] for a " + std::to_string(i.shape.rows) + "x" + std::to_string(i.shape.cols) + " grid");
  const auto table = f.read_all<std::int32_t>("action_table");
  for (int a = 0; a < actions.size(); ++a) {
    const auto& act = actions.action(a);
    if (table[size_t(a) * 3] != actions.grid().row(act.cell) || table[size_t(a) * 3 + 1] != actions.grid().col(act.cell) ||
        table[size_t(a) * 3 + 2] != act.dir)
      throw bad("action_table row " + std::to_string(a) + " does not match this build's action enumeration");
  }
  for_each_field(ef.data_, [&](const char* name, auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    v = f.read_all<T>(name);
  });
  check_contents(ef, actions, bad);
  return ef;
}

EpisodeRecord EpisodeFile::episode(std::int64_t e) const {
  if (e < 0 || e >= info_.episodes)
    throw std::out_of_range("episode " + std::to_string(e) + " of '" + path_ + "' (has " +
                            std::to_string(info_.episodes) + ")");
  EpisodeRecord r;
  r.resize(info_.shape);
  for_each_field2(r, const_cast<EpisodeRecord&>(data_), [&](const char*, auto& v, auto& all) {
    const auto per = static_cast<std::ptrdiff_t>(v.size());
    std::copy(all.begin() + per * e, all.begin() + per * (e + 1), v.begin());
  });
  return r;
}

namespace {
// A shard's config with what may differ between the shards of one dataset blanked: the thread
// count changes how fast a shard is written, never what it holds.
std::string shard_identity(const std::string& yaml, const std::string& path, const ConfigParser& parse) {
  try {
    const auto c = parse(yaml, path);
    c->threads = 0;
    return c->to_yaml();
  } catch (const std::exception&) {
    return yaml;  // a config this build cannot read: compared as written
  }
}
}  // namespace

void check_episode_output(const std::string& command, const std::string& out, const std::vector<std::string>& inputs,
                          bool overwrite) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto st = fs::status(out, ec);
  if (ec || !fs::exists(st)) return;
  if (!fs::is_regular_file(st))
    throw InputError(command + " -o '" + out + "': " + (fs::is_directory(st) ? "is a folder" : "is not a regular file") +
                     "; cdas writes an episode file only as a new or a regular file");
  for (const auto& in : inputs)
    if (fs::equivalent(in, out, ec))
      throw InputError(command + " -o '" + out + "': is one of its inputs ('" + in + "'); write to a new file");
  if (overwrite) return;
  bool episodes = false;
  try {
    const h5::File f = h5::File::open_read(out);
    episodes = f.has_attr("schema") && f.attr_string("schema") == kEpisodeSchema;
  } catch (const std::exception&) {
  }
  if (!episodes)
    throw InputError(command + " -o '" + out + "': exists and is not a cdas episode file; choose a new file or pass "
                     "--overwrite");
}

void merge_episode_files(const std::vector<std::string>& inputs, const std::string& out, const ConfigParser& parse) {
  if (inputs.empty()) throw InputError("merge: no input files");
  check_episode_output("merge", out, inputs, false);
  std::vector<EpisodeFile> files;
  for (const auto& p : inputs) files.push_back(EpisodeFile::open(p));
  std::sort(files.begin(), files.end(),
            [](const EpisodeFile& a, const EpisodeFile& b) { return a.info().first_episode < b.info().first_episode; });
  const EpisodeFileInfo& first = files.front().info();
  const std::string identity = shard_identity(first.config_yaml, files.front().path(), parse);
  std::int64_t next = 0;
  for (const auto& f : files) {
    const auto& i = f.info();
    if (shard_identity(i.config_yaml, f.path(), parse) != identity || i.seed != first.seed || i.episodes_total != first.episodes_total)
      throw InputError("merge: '" + f.path() + "' comes from another config or seed than '" +
                               files.front().path() + "'");
    if (i.first_episode != next)
      throw InputError("merge: episodes " + std::to_string(next) + ".." + std::to_string(i.first_episode - 1) +
                               " are missing or overlap (next file '" + f.path() + "' starts at " +
                               std::to_string(i.first_episode) + ")");
    next += i.episodes;
  }
  if (next != first.episodes_total)
    throw InputError("merge: the inputs hold episodes 0.." + std::to_string(next - 1) + " of " +
                             std::to_string(first.episodes_total) + "; shards are missing");
  EpisodeFileInfo info = first;
  info.first_episode = 0;
  info.shard_index = 0;
  info.shard_count = 1;
  info.episodes = first.episodes_total;
  const ActionTable actions(Grid{info.shape.rows, info.shape.cols}, info.fov_depth);
  EpisodeWriter w(out, info, actions);
  for (const auto& f : files)
    for (std::int64_t e = 0; e < f.episodes(); ++e) w.write(f.info().first_episode + e, f.episode(e));
  w.commit();
}

}  // namespace cdas
