#include "datasets/generate.h"

#include <cctype>

#include <spdlog/spdlog.h>

#include <chrono>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include "core/parallel.h"
#include "core/progress.h"
#include "core/rng.h"
#include "datasets/labels.h"
#include "sim/team.h"
#include "datasets/data_config.h"

namespace cdas {

namespace {

constexpr std::uint64_t kLabelStream = 5;
constexpr std::uint64_t kRollinStream = 6;

// Records the team's measurements in completion order, with the acting agent's belief and
// position at the time it decided, and its reward label. With a roll-in of m measurements, the
// decisions taken while fewer than m team measurements were complete are the roll-in policy's:
// their measurements are not recorded, and the record starts at the state the roll-in left.
class EpisodeRecorder final : public TeamObserver {
 public:
  EpisodeRecorder(const DataLayerConfig& c, const ActionTable& actions, std::uint64_t episode_seed, EpisodeRecord& rec,
                  const EpisodeShape& shape, int rollin)
      : actions_(actions),
        rec_(rec),
        shape_(shape),
        seed_(episode_seed),
        labeler_(parse_ts_sampler(c.label.sampler), parse_recovery_rule(c.recovery.rule), c.data.label_samples),
        pending_(static_cast<size_t>(c.team.agents)),
        rollin_(rollin) {}

  int recorded() const { return recorded_; }

  void on_decision(const AgentView& v, int action) override {
    Pending& p = pending_[static_cast<size_t>(v.agent)];
    p.rollin = v.step < rollin_;
    if (p.rollin) return;
    p.mean.assign(v.belief.mean().data(), v.belief.mean().data() + v.belief.cells());
    p.var.assign(v.belief.var().data(), v.belief.var().data() + v.belief.cells());
    p.position = v.position;
    Rng rng(derive_seed(seed_, {kLabelStream, static_cast<std::uint64_t>(decisions_++)}));
    p.reward = labeler_.label(v.belief, actions_, action, rng);
  }

  void on_measurement(const StepRecord& r) override {
    const Pending& p = pending_[static_cast<size_t>(r.agent)];
    if (p.rollin || recorded_ == shape_.steps) {
      if (recorded_ == 0) rec_.recovered[0] = r.recovered;  // recovery at the state the record starts from
      return;
    }
    const size_t t = static_cast<size_t>(recorded_++), n = static_cast<size_t>(shape_.cells()),
                 Q = static_cast<size_t>(shape_.max_cells);
    const auto& act = actions_.action(r.action);
    rec_.action[t * 4 + 0] = actions_.grid().row(act.cell);
    rec_.action[t * 4 + 1] = actions_.grid().col(act.cell);
    rec_.action[t * 4 + 2] = act.dir;
    rec_.action[t * 4 + 3] = r.action;
    rec_.agent[t] = r.agent;
    for (int k = 0; k < r.cells.size; ++k) {
      rec_.cells[t * Q + static_cast<size_t>(k)] = r.cells[k];
      rec_.obs[t * Q + static_cast<size_t>(k)] = r.y[k];
    }
    for (size_t i = 0; i < n; ++i) {
      rec_.mean[t * n + i] = static_cast<float>(p.mean[i]);
      rec_.var[t * n + i] = static_cast<float>(p.var[i]);
    }
    rec_.position[t] = p.position;
    rec_.travel_s[t] = r.travel_s;
    rec_.sensing_s[t] = r.sensing_s;
    rec_.time_s[t] = r.time_s;
    rec_.reward[t] = static_cast<float>(p.reward);
    rec_.recovered[t + 1] = r.recovered;
    if (static_cast<int>(t) + 1 == shape_.steps) {
      const auto& m = r.team_belief->mean();
      const auto& v = r.team_belief->var();
      for (size_t i = 0; i < n; ++i) {
        rec_.mean[(t + 1) * n + i] = static_cast<float>(m[static_cast<Eigen::Index>(i)]);
        rec_.var[(t + 1) * n + i] = static_cast<float>(v[static_cast<Eigen::Index>(i)]);
      }
      rec_.position[t + 1] = act.cell;
    }
  }

 private:
  struct Pending {
    std::vector<double> mean, var;
    int position = 0;
    double reward = 0;
    bool rollin = false;
  };
  const ActionTable& actions_;
  EpisodeRecord& rec_;
  const EpisodeShape& shape_;
  std::uint64_t seed_;
  RewardLabeler labeler_;
  std::vector<Pending> pending_;
  std::uint64_t decisions_ = 0;
  int rollin_ = 0;
  int recorded_ = 0;
};

// Acts as `rollin` while fewer than `m` team measurements are complete, then as `policy`.
class RolledInPolicy final : public Policy {
 public:
  RolledInPolicy(std::unique_ptr<Policy> rollin, std::unique_ptr<Policy> policy, int m)
      : rollin_(std::move(rollin)), policy_(std::move(policy)), m_(m) {}
  int decide(const AgentView& view, Rng& rng) override {
    return view.step < m_ ? rollin_->decide(view, rng) : policy_->decide(view, rng);
  }

 private:
  std::unique_ptr<Policy> rollin_, policy_;
  int m_;
};

EpisodeShape shape_of(const DataLayerConfig& c, const ActionTable& actions) {
  EpisodeShape s;
  s.rows = c.grid.rows;
  s.cols = c.grid.cols;
  s.steps = c.data.steps;
  s.max_cells = actions.max_cells();
  s.targets = c.targets.k;
  return s;
}

}  // namespace

void parse_shard(const std::string& text, int& index, int& count) {
  const auto slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    // Digits only on each side: std::stoi alone would take "+1", " 1" or "-0".
    for (size_t i = 0; i < text.size(); ++i)
      if (i != slash && !std::isdigit(static_cast<unsigned char>(text[i]))) throw std::invalid_argument("not a digit");
    size_t used = 0;
    index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("index");
    const std::string rest = text.substr(slash + 1);
    count = std::stoi(rest, &used);
    if (used != rest.size()) throw std::invalid_argument("count");
  } catch (const std::exception&) {
    throw ConfigError("--shard '" + text + "': expected i/N with integers, for example --shard 0/4");
  }
  if (count < 1 || index < 0 || index >= count)
    throw ConfigError("--shard '" + text + "': expected 0 <= i < N");
}

std::string shard_path(const std::string& out, int index, int count) {
  if (count == 1) return out;
  std::filesystem::path p(out);
  return (p.parent_path() / (p.stem().string() + ".shard" + std::to_string(index) + "of" + std::to_string(count) +
                             p.extension().string()))
      .string();
}

void simulate_episode(const DataLayerConfig& c, const PolicyRegistry& registry, const ActionTable& actions,
                      std::int64_t episode, EpisodeRecord& rec) {
  const EpisodeShape shape = shape_of(c, actions);
  rec.resize(shape);
  const auto seed = static_cast<std::uint64_t>(c.seed);
  const auto ue = static_cast<std::uint64_t>(episode);
  const Scenario scenario = indexed_scenario(actions.grid(), c.targets.k, c.team.agents, seed, ue);
  for (size_t j = 0; j < scenario.targets.size(); ++j) rec.targets[j] = scenario.targets[j];
  const std::uint64_t episode_seed = indexed_episode_seed(seed, ue);
  int rollin = 0;
  if (!c.data.rollin_policy.empty()) {
    Rng rollin_rng(derive_seed(seed, {ue, kRollinStream}));
    rollin = static_cast<int>(rollin_rng.below(static_cast<std::uint64_t>(c.data.rollin_steps) + 1));
  }
  const PolicyContext ctx{c, actions, static_cast<int>(episode)};
  std::vector<std::unique_ptr<Policy>> owned;
  std::vector<Policy*> team;
  for (int j = 0; j < c.team.agents; ++j) {
    if (rollin > 0)
      owned.push_back(std::make_unique<RolledInPolicy>(registry.create(c.data.rollin_policy, ctx),
                                                       registry.create(c.data.policy, ctx), rollin));
    else
      owned.push_back(registry.create(c.data.policy, ctx));
    team.push_back(owned.back().get());
  }
  EpisodeRecorder recorder(c, actions, episode_seed, rec, shape, rollin);
  const TeamSimulator sim(actions, TeamSettings::from_config(c));
  // At most rollin + agents - 1 decisions are the roll-in's (each agent has one in flight), so
  // this many measurements leave data.steps of the policy's to record.
  const int measurements = rollin > 0 ? c.data.steps + rollin + c.team.agents - 1 : c.data.steps;
  const EpisodeResult res = sim.run(scenario, team, measurements, episode_seed, &recorder);
  if (rollin == 0) rec.recovered[0] = res.recovered[0];
  if (recorder.recorded() != c.data.steps)  // the bound above makes this unreachable
    throw std::logic_error("generate: episode " + std::to_string(episode) + " recorded " +
                           std::to_string(recorder.recorded()) + " of " + std::to_string(c.data.steps) + " steps");
}

GenerateSummary generate_episodes(const DataLayerConfig& c, const PolicyRegistry& registry, const GenerateOptions& o) {
  for (const auto& [key, name] : {std::pair<const char*, const std::string&>{"data.policy", c.data.policy},
                                   {"data.rollin_policy", c.data.rollin_policy}}) {
    if (!name.empty()) registry.require(c.source, key, name);  // an empty data.policy is refused when read
  }
  c.validate_data();  // a config built in code has not been through load_config's validation
  const ActionTable actions(Grid{c.grid.rows, c.grid.cols}, c.sensing.fov_depth);
  const std::int64_t E = c.data.episodes;
  const std::int64_t first = E * o.shard_index / o.shard_count;
  const std::int64_t last = E * (o.shard_index + 1) / o.shard_count;
  GenerateSummary summary;
  summary.path = o.out.empty() ? shard_path(c.data.out, o.shard_index, o.shard_count) : o.out;
  check_episode_output("generate", summary.path, {}, o.overwrite);
  summary.first_episode = first;
  summary.episodes = last - first;

  EpisodeFileInfo info;
  info.shape = shape_of(c, actions);
  info.config_yaml = c.to_yaml();
  info.seed = c.seed;
  info.fov_depth = c.sensing.fov_depth;
  info.sigma = c.sensing.sigma;
  info.agents = c.team.agents;
  info.episodes_total = E;
  info.first_episode = first;
  info.episodes = last - first;
  info.shard_index = o.shard_index;
  info.shard_count = o.shard_count;
  info.label_samples = c.data.label_samples;
  info.label_sampler = c.label.sampler;
  info.policy = c.data.policy;
  EpisodeWriter writer(summary.path, info, actions);

  const auto t0 = std::chrono::steady_clock::now();
  const int threads = c.resolved_threads();
  const std::int64_t block = std::max<std::int64_t>(64, 16 * threads);
  Progress progress("generate", last - first, "episodes");
  std::vector<EpisodeRecord> records(static_cast<size_t>(block));
  double reward_sum = 0;
  std::int64_t recovered = 0;
  for (std::int64_t b0 = first; b0 < last; b0 += block) {
    const std::int64_t b1 = std::min(last, b0 + block);
    parallel_for(b0, b1, threads, [&](std::int64_t e) {
      simulate_episode(c, registry, actions, e, records[static_cast<size_t>(e - b0)]);
      if (o.progress) progress.advance();
    });
    for (std::int64_t e = b0; e < b1; ++e) {
      const EpisodeRecord& r = records[static_cast<size_t>(e - b0)];
      writer.write(e - first, r);
      for (float x : r.reward) reward_sum += x;
      recovered += r.recovered.back();
    }
    if (o.on_episode) o.on_episode(b1 - first, last - first);
  }
  writer.commit();
  progress.finish();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary.mean_reward = summary.episodes ? reward_sum / (static_cast<double>(summary.episodes) * c.data.steps) : 0.0;
  summary.recovered_at_end = summary.episodes ? static_cast<double>(recovered) / static_cast<double>(summary.episodes) : 0.0;
  return summary;
}

}  // namespace cdas
