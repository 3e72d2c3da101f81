// cdas._core: the C++ side of the Python package (python/cdas/__init__.py shapes the arguments).
// It binds the libraries as they are: configs (config/config.h), the team simulator one decision
// at a time (sim/team.h, TeamEpisode), every registered policy, Python policies that the C++
// evaluator calls from its trial pool, evaluate, generate and episode files.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/config.h"
#include "core/errors.h"
#include "core/rng.h"
#include "datasets/episodes.h"
#include "datasets/generate.h"
#include "eval/evaluate.h"
#include "eval/summary.h"
#include "planner/catalog.h"
#include "planner/diffusion_planner.h"
#include "policies/builtin.h"
#include "policies/eig.h"
#include "sim/team.h"

namespace py = pybind11;
using namespace cdas;

namespace {

// ---- policies by name ------------------------------------------------------------------------

std::set<std::string>& python_policy_names() {
  static std::set<std::string> names;
  return names;
}

PolicyRegistry& registry() {
  static PolicyRegistry r = [] {
    PolicyRegistry reg;
    register_search_policies(reg);
    register_learned_policies(reg);
    return reg;
  }();
  return r;
}

void check_id(const ActionTable& a, int id) {
  if (id < 0 || id >= a.size())
    throw std::invalid_argument("action " + std::to_string(id) + " is out of range (valid: 0.." + std::to_string(a.size() - 1) + ")");
}

// Deleted with the GIL held; left alone once the interpreter is gone (the registry is a static).
void release_python(py::object* o) {
  if (!Py_IsInitialized()) return;
  py::gil_scoped_acquire gil;
  delete o;
}

// ---- what a policy sees ----------------------------------------------------------------------

struct EnvCore;

// One agent's view at one decision: a copy of its belief (so the arrays stay valid), its position
// and clock, and its random stream. Made by Env (the stream is the env's, while that episode lasts)
// or by the evaluator for a Python policy (the stream only during that decide call).
struct Observation {
  KalmanBelief belief;
  std::shared_ptr<const ActionTable> actions;
  CostModel cost;
  int agent = 0, team_size = 1, position = 0, step = 0;
  double time_s = 0;
  std::shared_ptr<EnvCore> env;  // Env observations
  std::uint64_t episode = 0;     // which of env's episodes
  Rng* call_rng = nullptr;       // evaluator observations: valid while *in_call
  std::shared_ptr<bool> in_call;

  // The view's belief copied; `actions` is the view's table, owned.
  Observation(const AgentView& v, std::shared_ptr<const ActionTable> table)
      : belief(v.belief), actions(std::move(table)), cost(v.cost), agent(v.agent), team_size(v.team_size),
        position(v.position), step(v.step), time_s(v.time_s) {}

  Rng& rng() const;
  AgentView view() const { return AgentView{*actions, belief, cost, agent, team_size, position, time_s, step}; }
};

py::array_t<double> grid_array(const Eigen::ArrayXd& values, const Grid& grid, py::handle owner) {
  py::array_t<double> a({static_cast<py::ssize_t>(grid.rows), static_cast<py::ssize_t>(grid.cols)}, values.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// ---- the steppable search -------------------------------------------------------------------

// Trial `trial` of `seed` as `cdas evaluate` runs it.
std::unique_ptr<TeamEpisode> start_trial(const ActionTable& actions, const TeamSettings& settings, const Config& config,
                                         std::uint64_t seed, int trial) {
  const auto ut = static_cast<std::uint64_t>(trial);
  return std::make_unique<TeamEpisode>(actions, settings,
                                       indexed_scenario(actions.grid(), config.targets.k, settings.agents, seed, ut),
                                       config.eval.max_measurements, indexed_episode_seed(seed, ut));
}

struct EnvCore {
  std::shared_ptr<const Config> config;
  std::shared_ptr<const ActionTable> actions;
  TeamSettings settings;
  std::uint64_t seed = 0;
  int trial = 0;
  std::uint64_t episode_count = 0;
  std::unique_ptr<TeamEpisode> episode;
};

Rng& Observation::rng() const {
  if (env) {
    if (!env->episode || env->episode_count != episode)
      throw std::invalid_argument("this observation belongs to an earlier episode of its Env (reset since)");
    return env->episode->policy_rng(agent);
  }
  if (!in_call || !*in_call) throw std::invalid_argument("this view's random stream is valid only inside decide()");
  return *call_rng;
}

class Env {
 public:
  Env(std::shared_ptr<const Config> config, std::int64_t seed) : core_(std::make_shared<EnvCore>()) {
    core_->config = config;
    core_->actions = std::make_shared<ActionTable>(Grid{config->grid.rows, config->grid.cols}, config->sensing.fov_depth);
    core_->settings = trial_settings(*config);
    core_->settings.stop_at_recovery = true;  // the search is over at the first full recovery
    core_->seed = static_cast<std::uint64_t>(seed);
  }

  // Trial `trial` of seed `seed`: the targets, starts and streams of that trial in `cdas evaluate`.
  py::tuple reset(std::int64_t seed, int trial) {
    if (trial < 0) throw std::invalid_argument("reset: trial must be >= 0, got " + std::to_string(trial));
    core_->seed = static_cast<std::uint64_t>(seed);
    core_->trial = trial;
    core_->episode.reset();
    core_->episode = start_trial(*core_->actions, core_->settings, *core_->config, core_->seed, trial);
    ++core_->episode_count;
    py::dict info = info_dict(false);
    return py::make_tuple(observations(), info);
  }

  py::tuple step(py::handle actions) {
    TeamEpisode& e = running();
    const int J = core_->settings.agents;
    if (J == 1) {
      if (py::isinstance<py::dict>(actions))
        throw std::invalid_argument("step: one agent takes an action id, not a dict");
      act(e, action_id(actions, 0));
    } else {
      if (!py::isinstance<py::dict>(actions))
        throw std::invalid_argument("step: " + std::to_string(J) + " agents take a dict {agent: action id} of the acting agents");
      const auto chosen = actions.cast<py::dict>();
      const std::vector<int> acting = acting_agents();
      if (chosen.size() != acting.size()) throw std::invalid_argument("step: expected actions for agents " + join(acting));
      for (int j : acting) {
        if (!chosen.contains(py::int_(j))) throw std::invalid_argument("step: expected actions for agents " + join(acting));
      }
      for (int j : acting) act(e, action_id(chosen[py::int_(j)], j));
    }
    const bool terminated = e.result().first_recovery >= 0;
    const bool truncated = !terminated && e.done();
    // Every step ends with one team measurement: -1 each, the search's cost in measurements.
    const double reward = -1.0;
    py::dict info = info_dict(true);
    if (J == 1) return py::make_tuple(observation(0), reward, terminated, truncated, info);
    py::dict rewards, terms, truncs, infos;
    for (int j = 0; j < J; ++j) {
      rewards[py::int_(j)] = reward;
      terms[py::int_(j)] = terminated;
      truncs[py::int_(j)] = truncated;
      infos[py::int_(j)] = info;
    }
    return py::make_tuple(observations(), rewards, terms, truncs, infos);
  }

  // All agents at time 0, then whichever is free first.
  std::vector<int> acting_agents() const {
    if (!core_->episode) return {};
    const auto& d = core_->episode->deciding();
    return std::vector<int>(d.begin(), d.end());
  }

  py::dict truth() const {
    const TeamEpisode& e = started();
    py::dict d;
    d["targets"] = e.scenario().targets;
    d["starts"] = e.scenario().starts;
    py::array_t<std::uint8_t> t({static_cast<py::ssize_t>(core_->actions->grid().rows),
                                 static_cast<py::ssize_t>(core_->actions->grid().cols)});
    std::copy(e.scenario().truth.begin(), e.scenario().truth.end(), t.mutable_data());
    d["truth"] = t;
    return d;
  }

  py::dict result() const {
    const EpisodeResult& r = started().result();
    py::dict d;
    d["recovered"] = py::array_t<std::uint8_t>(static_cast<py::ssize_t>(r.recovered.size()), r.recovered.data());
    d["team_cost_s"] = py::array_t<double>(static_cast<py::ssize_t>(r.team_cost_s.size()), r.team_cost_s.data());
    d["first_recovery"] = r.first_recovery < 0 ? py::object(py::none()) : py::object(py::int_(r.first_recovery));
    d["cost_to_recovery_s"] = r.first_recovery < 0 ? py::object(py::none()) : py::object(py::float_(r.cost_to_recovery_s));
    return d;
  }

  const ActionTable& actions() const { return *core_->actions; }
  std::shared_ptr<const ActionTable> actions_ptr() const { return core_->actions; }
  int agents() const { return core_->settings.agents; }
  int trial() const { return core_->trial; }
  std::int64_t seed() const { return static_cast<std::int64_t>(core_->seed); }
  const Config& config() const { return *core_->config; }
  bool done() const { return !core_->episode || core_->episode->done(); }

  Observation observation(int agent) const {
    const TeamEpisode& e = started();
    Observation o(e.view(agent), core_->actions);
    o.env = core_;
    o.episode = core_->episode_count;
    return o;
  }

 private:
  const TeamEpisode& started() const {
    if (!core_->episode) throw std::invalid_argument("the Env has no episode: call reset() first");
    return *core_->episode;
  }
  TeamEpisode& running() {
    started();
    if (core_->episode->done())
      throw std::invalid_argument("step after the episode ended (terminated or truncated): call reset()");
    return *core_->episode;
  }
  int action_id(py::handle a, int agent) const {
    if (!py::isinstance<py::int_>(a) && !py::hasattr(a, "__index__"))
      throw std::invalid_argument("step: the action of agent " + std::to_string(agent) + " must be an integer id, got " +
                                  std::string(py::str(py::type::of(a).attr("__name__"))));
    const long long id = a.cast<long long>();
    if (id < 0 || id >= core_->actions->size())
      throw std::invalid_argument("step: agent " + std::to_string(agent) + ": action " + std::to_string(id) +
                                  " is out of range (valid: 0.." + std::to_string(core_->actions->size() - 1) + ")");
    return static_cast<int>(id);
  }
  void act(TeamEpisode& e, int action) { e.act(action); }
  py::object observations() const {
    if (core_->settings.agents == 1) return py::cast(observation(0));
    py::dict d;
    for (int j : acting_agents()) d[py::int_(j)] = observation(j);
    return d;
  }
  py::dict info_dict(bool stepped) const {
    const TeamEpisode& e = started();
    py::dict d;
    d["acting"] = acting_agents();
    d["measurements"] = e.measurements();
    d["time_s"] = e.time_s();
    d["team_cost_s"] = e.team_cost_s();
    d["recovered"] = e.result().recovered[static_cast<size_t>(e.measurements())] != 0;
    d["first_recovery"] = e.result().first_recovery < 0 ? py::object(py::none()) : py::object(py::int_(e.result().first_recovery));
    d["trial"] = core_->trial;
    if (stepped) d["agent"] = e.last_measured_agent();
    return d;
  }
  static std::string join(const std::vector<int>& v) {
    std::string s;
    for (int j : v) s += (s.empty() ? "" : ", ") + std::to_string(j);
    return s;
  }

  std::shared_ptr<EnvCore> core_;
};

// ---- C++ policies called from Python ---------------------------------------------------------

class PolicyHandle {
 public:
  PolicyHandle(const std::string& name, std::shared_ptr<const Config> config)
      : name_(name), config_(std::move(config)),
        actions_(std::make_shared<ActionTable>(Grid{config_->grid.rows, config_->grid.cols}, config_->sensing.fov_depth)) {
    if (!registry().contains(name))
      throw std::invalid_argument("unknown policy '" + name + "'; known policies: " + registry().names_joined());
    policy_ = registry().create(name, PolicyContext{*config_, *actions_});
  }
  int decide(const Observation& obs) {
    const ActionTable& a = *obs.actions;
    if (a.grid().rows != actions_->grid().rows || a.grid().cols != actions_->grid().cols || a.size() != actions_->size())
      throw std::invalid_argument("policy '" + name_ + "' was made for a " + std::to_string(actions_->grid().rows) + "x" +
                                  std::to_string(actions_->grid().cols) + " grid with " + std::to_string(actions_->size()) +
                                  " actions; the observation is of another setting");
    Rng& rng = obs.rng();
    const AgentView view = obs.view();
    int action;
    {
      py::gil_scoped_release release;
      action = policy_->decide(view, rng);
    }
    return action;
  }
  const std::string& name() const { return name_; }
  // das / cdas: the plans of the last decision and what ranked them.
  py::dict last_plans() const {
    const auto* planner = dynamic_cast<const DiffusionPlannerPolicy*>(policy_.get());
    if (!planner)
      throw std::invalid_argument("policy '" + name_ + "' keeps no plans; last_plans() is for the diffusion planners (das, cdas)");
    const DiffusionPlannerPolicy::Decision& d = planner->last();
    if (d.best < 0) throw std::invalid_argument("policy '" + name_ + "' has not decided yet; call decide(obs) first");
    const auto N = static_cast<py::ssize_t>(d.scores.size()), H = static_cast<py::ssize_t>(d.actions.size()) / N;
    py::array_t<int> actions({N, H});
    std::copy(d.actions.begin(), d.actions.end(), actions.mutable_data());
    const auto vector_or_none = [](const std::vector<double>& v) -> py::object {
      if (v.empty()) return py::none();
      return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
    };
    py::dict out;
    out["actions"] = actions;
    out["scores"] = vector_or_none(d.scores);
    out["travel_cells"] = vector_or_none(d.travel_cells);
    out["gains"] = vector_or_none(d.gains);
    out["rollout_measurements"] = vector_or_none(d.rollout_measurements);
    out["best"] = d.best;
    out["ranking"] = describe_ranking(planner->ranking());
    return out;
  }

 private:
  std::string name_;
  std::shared_ptr<const Config> config_;
  std::shared_ptr<ActionTable> actions_;
  std::unique_ptr<Policy> policy_;
};

// ---- Python policies called from C++ ---------------------------------------------------------

// A Python policy object, one per agent and trial, as the registry makes every policy. Each call
// holds the GIL; an exception in Python stops the run with its traceback and the trial named.
class PythonPolicy final : public Policy {
 public:
  // `actions`: the evaluator's table, copied once per policy object so that a view kept after its
  // call still has it.
  PythonPolicy(std::string name, py::object object, int trial, std::shared_ptr<const ActionTable> actions)
      : name_(std::move(name)), object_(new py::object(std::move(object))), trial_(trial), actions_(std::move(actions)) {}
  ~PythonPolicy() override { release_python(object_); }
  int decide(const AgentView& view, Rng& rng) override {
    py::gil_scoped_acquire gil;
    // The view is shared with Python for this call only.
    auto in_call = std::make_shared<bool>(true);
    Observation obs(view, actions_);
    obs.call_rng = &rng;
    obs.in_call = in_call;
    long long action = -1;
    try {
      py::object out = object_->attr("decide")(py::cast(std::move(obs)));
      *in_call = false;
      action = out.cast<long long>();
    } catch (py::error_already_set& e) {
      *in_call = false;
      throw std::runtime_error(where(view) + " raised:\n" + traceback_of(e));
    } catch (const py::cast_error&) {
      *in_call = false;
      throw std::runtime_error(where(view) + ": decide() must return an integer action id");
    }
    if (action < 0 || action >= view.actions.size())
      throw std::runtime_error(where(view) + ": decide() returned action " + std::to_string(action) + " (valid: 0.." +
                               std::to_string(view.actions.size() - 1) + ")");
    return static_cast<int>(action);
  }

 private:
  std::string where(const AgentView& view) const {
    return "Python policy '" + name_ + "' (trial " + std::to_string(trial_) + ", agent " + std::to_string(view.agent) +
           ", measurement " + std::to_string(view.step) + ")";
  }
  static std::string traceback_of(py::error_already_set& e) {
    try {
      py::object lines = py::module_::import("traceback").attr("format_exception")(e.type(), e.value(), e.trace());
      return py::str("").attr("join")(lines).cast<std::string>();
    } catch (...) {
      return e.what();
    }
  }

  std::string name_;
  py::object* object_;  // deleted with the GIL held
  int trial_;
  std::shared_ptr<const ActionTable> actions_;
};

void register_python_policy(const std::string& name, py::object factory, const std::string& summary) {
  if (name.empty()) throw std::invalid_argument("register_policy: the name is empty");
  auto& mine = python_policy_names();
  if (registry().contains(name) && !mine.count(name))
    throw std::invalid_argument("register_policy: '" + name + "' is a built-in policy; choose another name");
  if (!py::hasattr(factory, "__call__")) throw std::invalid_argument("register_policy: the factory must be callable");
  if (mine.count(name)) registry().remove(name);
  auto shared = std::shared_ptr<py::object>(new py::object(std::move(factory)), release_python);
  registry().add(name, summary.empty() ? "Python policy" : summary, [name, shared](const PolicyContext& ctx) -> std::unique_ptr<Policy> {
    py::gil_scoped_acquire gil;
    py::object made;
    try {
      made = (*shared)();
    } catch (py::error_already_set& e) {
      throw std::runtime_error("Python policy '" + name + "': its factory raised: " + std::string(e.what()));
    }
    if (!py::hasattr(made, "decide"))
      throw std::runtime_error("Python policy '" + name + "': the factory made an object without decide(view)");
    return std::make_unique<PythonPolicy>(name, std::move(made), ctx.trial, std::make_shared<const ActionTable>(ctx.actions));
  });
  mine.insert(name);
}

// ---- jobs ------------------------------------------------------------------------------------

std::shared_ptr<const Config> load(const std::string& path, const std::vector<std::string>& overrides) {
  return std::make_shared<const Config>(load_config(path, overrides));
}

std::shared_ptr<const Config> parse(const std::string& yaml, const std::string& source,
                                    const std::vector<std::string>& overrides) {
  return std::make_shared<const Config>(parse_config(yaml, source, overrides));
}

// A progress callback, from any thread; its exception stops the job with the traceback.
void call_progress(const py::object& progress, std::int64_t done, std::int64_t total) {
  py::gil_scoped_acquire gil;
  try {
    progress(done, total);
  } catch (py::error_already_set& e) {
    throw std::runtime_error(std::string("the progress callback raised: ") + e.what());
  }
}

std::string evaluate(const Config& config, const py::object& progress) {
  EvaluateOptions options;
  options.progress = false;
  if (!progress.is_none()) {
    options.on_trial = [&](std::int64_t done, std::int64_t total) { call_progress(progress, done, total); };
  }
  std::vector<PolicySummary> summaries;
  {
    py::gil_scoped_release release;
    summaries = evaluate_policies(config, registry(), options);
  }
  ShardInfo whole;
  whole.trials = config.eval.trials;
  return results_json(config, summaries, whole);
}

py::dict generate(const Config& config, const std::string& out, bool overwrite, const py::object& progress) {
  GenerateOptions options;
  options.out = out;
  options.overwrite = overwrite;
  options.progress = false;
  if (!progress.is_none()) {
    options.on_episode = [&](std::int64_t done, std::int64_t total) { call_progress(progress, done, total); };
  }
  GenerateSummary s;
  {
    py::gil_scoped_release release;
    s = generate_episodes(config, registry(), options);
  }
  py::dict d;
  d["path"] = s.path;
  d["episodes"] = s.episodes;
  d["seconds"] = s.seconds;
  d["mean_reward"] = s.mean_reward;
  d["recovered_at_end"] = s.recovered_at_end;
  return d;
}

template <class T>
py::array_t<T> shaped(const std::vector<T>& v, std::vector<py::ssize_t> shape) {
  py::array_t<T> a(shape);
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::dict read_episodes(const std::string& path) {
  const EpisodeFile f = EpisodeFile::open(path);
  const EpisodeShape& s = f.shape();
  const EpisodeRecord& r = f.all();
  const auto E = static_cast<py::ssize_t>(f.episodes());
  const py::ssize_t T = s.steps, R = s.rows, C = s.cols, K = s.max_cells;
  py::dict d;
  // As in the file: [E, T, 4] actions as (row, col, dir, id), beliefs and positions
  // before every step and after the last ([E, T + 1, ...]).
  d["action"] = shaped(r.action, {E, T, 4});
  d["agent"] = shaped(r.agent, {E, T});
  d["position"] = shaped(r.position, {E, T + 1});
  d["cells"] = shaped(r.cells, {E, T, K});
  d["obs"] = shaped(r.obs, {E, T, K});
  d["mean"] = shaped(r.mean, {E, T + 1, R, C});
  d["var"] = shaped(r.var, {E, T + 1, R, C});
  d["reward"] = shaped(r.reward, {E, T});
  d["recovered"] = shaped(r.recovered, {E, T + 1});
  d["travel_s"] = shaped(r.travel_s, {E, T});
  d["sensing_s"] = shaped(r.sensing_s, {E, T});
  d["time_s"] = shaped(r.time_s, {E, T});
  d["targets"] = shaped(r.targets, {E, static_cast<py::ssize_t>(s.targets)});
  py::dict info;
  info["rows"] = s.rows;
  info["cols"] = s.cols;
  info["steps"] = s.steps;
  info["episodes"] = f.episodes();
  info["agents"] = f.info().agents;
  info["sigma"] = f.info().sigma;
  info["fov_depth"] = f.info().fov_depth;
  info["seed"] = f.info().seed;
  info["policy"] = f.info().policy;
  info["config_yaml"] = f.info().config_yaml;
  d["info"] = info;
  return d;
}

// scripts/bench_python.py: `steps` decisions of one agent (one team measurement each) in the same episodes in C++ alone, the actions
// taken in turn from `actions`; the wall time in seconds.
double time_cpp_steps(const Config& config, std::int64_t seed, std::int64_t steps, const std::vector<int>& actions) {
  if (actions.empty()) throw std::invalid_argument("time_cpp_steps: no actions");
  const ActionTable table(Grid{config.grid.rows, config.grid.cols}, config.sensing.fov_depth);
  TeamSettings settings = trial_settings(config);
  settings.stop_at_recovery = true;
  for (int a : actions) check_id(table, a);
  py::gil_scoped_release release;
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<TeamEpisode> e;
  int trial = 0;
  std::size_t next = 0;
  for (std::int64_t s = 0; s < steps; ++s) {
    if (!e || e->done()) e = start_trial(table, settings, config, static_cast<std::uint64_t>(seed), trial++);
    e->act(actions[next++ % actions.size()]);
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "cdas: cost-aware diffusion active search (the compiled core)";

  // The CLI's refusals keep their messages: a config or input problem is a ValueError, a failed
  // write or a run that went wrong a RuntimeError.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {  // ConfigError included
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<Config, std::shared_ptr<Config>>(m, "Config", "A resolved config (every key, validated)")
      .def("to_yaml", [](const Config& c) { return c.to_yaml(); }, "The config as YAML that load_config reads back to the same values")
      .def("to_json", [](const Config& c) { return c.to_json(); })
      .def("value_of", [](const Config& c, const std::string& key) { return c.value_of(key); }, py::arg("key"),
           "One dotted key's value as text, or a section's lines")
      .def_property_readonly("source", [](const Config& c) { return c.source; })
      .def("__str__", [](const Config& c) { return c.to_string(); });
  m.def("_load_config", &load, py::arg("path"), py::arg("overrides"));
  m.def("_parse_config", &parse, py::arg("yaml"), py::arg("source"), py::arg("overrides"));

  py::class_<Rng>(m, "Rng", "An agent's random stream (xoshiro256**, as every C++ policy draws from it)")
      .def("uniform", &Rng::uniform, "A double in [0, 1)")
      .def("normal", [](Rng& r) { return r.normal(); }, "A standard normal draw")
      .def("below", [](Rng& r, std::uint64_t n) {
        if (n == 0) throw std::invalid_argument("below(n): n must be >= 1");
        return r.below(n);
      }, py::arg("n"), "An integer in [0, n)");

  py::class_<ActionTable, std::shared_ptr<ActionTable>>(m, "Actions", "The sensing actions of a grid: a cell and a direction each")
      .def("__len__", &ActionTable::size)
      .def_property_readonly("rows", [](const ActionTable& a) { return a.grid().rows; })
      .def_property_readonly("cols", [](const ActionTable& a) { return a.grid().cols; })
      .def_property_readonly("fov_depth", &ActionTable::fov_depth)
      .def("cell", [](const ActionTable& a, int id) { return check_id(a, id), a.action(id).cell; }, py::arg("id"),
           "Where the agent stands while sensing (row * cols + col)")
      .def("direction", [](const ActionTable& a, int id) { return check_id(a, id), a.action(id).dir; }, py::arg("id"))
      .def("cells", [](const ActionTable& a, int id) {
        check_id(a, id);
        const CellSpan c = a.cells(id);
        return std::vector<int>(c.begin(), c.end());
      }, py::arg("id"), "The cells the action senses, nearest first")
      .def("id_of", &ActionTable::id_of, py::arg("cell"), py::arg("direction"), "The action at (cell, direction), or -1")
      .def("describe", [](const ActionTable& a, int id) { return check_id(a, id), a.describe(id); }, py::arg("id"))
      .def("sensed", [](const ActionTable& a) {
        // [actions, cells] 0/1: the sensed cells of every action, for vectorised numpy policies.
        py::array_t<std::uint8_t> m({static_cast<py::ssize_t>(a.size()), static_cast<py::ssize_t>(a.grid().cells())});
        auto w = m.mutable_unchecked<2>();
        for (py::ssize_t i = 0; i < w.shape(0); ++i)
          for (py::ssize_t c = 0; c < w.shape(1); ++c) w(i, c) = 0;
        for (int i = 0; i < a.size(); ++i)
          for (int c : a.cells(i)) w(i, c) = 1;
        return m;
      });

  py::class_<Observation>(m, "Observation", "One agent's view when it decides: its belief, position and clock")
      .def_property_readonly("mean", [](py::object self) {
        const auto& o = self.cast<const Observation&>();
        return grid_array(o.belief.mean(), o.actions->grid(), self);
      }, "The belief mean over the grid [rows, cols] (read-only)")
      .def_property_readonly("var", [](py::object self) {
        const auto& o = self.cast<const Observation&>();
        return grid_array(o.belief.var(), o.actions->grid(), self);
      }, "The belief variance over the grid [rows, cols] (read-only)")
      .def_property_readonly("probability", [](const Observation& o) {
        const Eigen::ArrayXd p = o.belief.probabilities();
        py::array_t<double> a({static_cast<py::ssize_t>(o.actions->grid().rows), static_cast<py::ssize_t>(o.actions->grid().cols)});
        std::copy(p.data(), p.data() + p.size(), a.mutable_data());
        return a;
      }, "Each cell's posterior probability of a target")
      .def_property_readonly("bernoulli_gains", [](const Observation& o) {
        py::array_t<double> a({static_cast<py::ssize_t>(o.actions->grid().rows), static_cast<py::ssize_t>(o.actions->grid().cols)});
        double* g = a.mutable_data();
        for (int i = 0; i < o.belief.cells(); ++i) g[i] = EigPolicy::bernoulli_cell_gain(o.belief.log_odds(i), o.belief.sigma());
        return a;
      }, "Each cell's observation-aware EIG of one more look, as eig_bernoulli scores it [rows, cols]")
      .def_readonly("agent", &Observation::agent)
      .def_readonly("team_size", &Observation::team_size)
      .def_readonly("position", &Observation::position, "The current cell (row * cols + col)")
      .def_readonly("time_s", &Observation::time_s, "The agent's clock, simulated seconds")
      .def_readonly("step", &Observation::step, "Team measurements completed so far")
      .def_property_readonly("sigma", [](const Observation& o) { return o.belief.sigma(); })
      .def_property_readonly("actions", [](const Observation& o) { return o.actions; })
      .def_property_readonly("action_mask", [](const Observation& o) {
        py::array_t<bool> m(static_cast<py::ssize_t>(o.actions->size()));
        std::fill(m.mutable_data(), m.mutable_data() + m.size(), true);
        return m;
      }, "Which actions are valid (every action of the table, from any cell)")
      .def_property_readonly("rng", [](const Observation& o) -> Rng& { return o.rng(); }, py::return_value_policy::reference,
                             "This agent's policy stream, the one the C++ policies draw from")
      .def("travel_s", [](const Observation& o, int id) {
        check_id(*o.actions, id);
        return o.cost.travel_s(o.actions->grid(), o.position, o.actions->action(id).cell);
      }, py::arg("action"), "Seconds to reach the action's cell from here")
      .def("__getitem__", [](py::object self, const std::string& key) { return self.attr(key.c_str()); },
           "obs['mean'] is obs.mean (the Gymnasium dict style)");

  py::class_<Env>(m, "_Env")
      .def(py::init<std::shared_ptr<const Config>, std::int64_t>())
      .def("reset", &Env::reset, py::arg("seed"), py::arg("trial"))
      .def("step", &Env::step, py::arg("actions"))
      .def("observation", &Env::observation, py::arg("agent"))
      .def("acting_agents", &Env::acting_agents)
      .def("unwrapped_truth", &Env::truth)
      .def("result", &Env::result)
      .def_property_readonly("actions", &Env::actions_ptr)
      .def_property_readonly("agents", &Env::agents)
      .def_property_readonly("trial", &Env::trial)
      .def_property_readonly("seed", &Env::seed)
      .def_property_readonly("done", &Env::done)
      .def_property_readonly("config", [](const Env& e) { return std::make_shared<Config>(e.config()); });

  py::class_<PolicyHandle>(m, "Policy", "A registered policy for one agent; decide(obs) gives its action")
      .def(py::init<const std::string&, std::shared_ptr<const Config>>(), py::arg("name"), py::arg("config"))
      .def("decide", &PolicyHandle::decide, py::arg("obs"))
      .def("last_plans", &PolicyHandle::last_plans,
           "das / cdas: the last decision's plans, actions [N, H], with scores, travel_cells, gains and "
           "rollout_measurements [N] (None where the ranking has no such term), the executed plan `best` "
           "and the ranking's description")
      .def_property_readonly("name", &PolicyHandle::name);

  m.def("_policy_names", [] {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& n : registry().names()) out.emplace_back(n, registry().summary(n));
    return out;
  });
  m.def("_register_policy", &register_python_policy, py::arg("name"), py::arg("factory"), py::arg("summary"));
  m.def("_evaluate", &evaluate, py::arg("config"), py::arg("progress"));
  m.def("_generate", &generate, py::arg("config"), py::arg("out"), py::arg("overwrite"), py::arg("progress"));
  m.def("_time_cpp_steps", &time_cpp_steps, py::arg("config"), py::arg("seed"), py::arg("steps"), py::arg("actions"));
  m.def("read_episodes", &read_episodes, py::arg("path"),
        "An episode file (cdas generate) as numpy arrays [episodes, steps, ...] and its info");
}
