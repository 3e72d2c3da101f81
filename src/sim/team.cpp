#include "sim/team.h"

#include <chrono>
#include <stdexcept>
#include <string>

#include "sim/sim_config.h"

namespace cdas {

Scenario sample_scenario(const Grid& grid, int k, int agents, Rng& rng) {
  const int n = grid.cells();
  if (k < 1 || k > n) throw std::invalid_argument("sample_scenario: k must be in [1, cells]");
  std::vector<int> cells(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) cells[static_cast<size_t>(i)] = i;
  Scenario s;
  for (int j = 0; j < k; ++j) {  // partial Fisher-Yates: k distinct cells
    const int pick = j + static_cast<int>(rng.below(static_cast<std::uint64_t>(n - j)));
    std::swap(cells[static_cast<size_t>(j)], cells[static_cast<size_t>(pick)]);
    s.targets.push_back(cells[static_cast<size_t>(j)]);
  }
  s.truth.assign(static_cast<size_t>(n), 0);
  for (int t : s.targets) s.truth[static_cast<size_t>(t)] = 1;
  for (int a = 0; a < agents; ++a) s.starts.push_back(static_cast<int>(rng.below(static_cast<std::uint64_t>(n))));
  return s;
}

Scenario indexed_scenario(const Grid& grid, int k, int agents, std::uint64_t seed, std::uint64_t index) {
  Rng rng(derive_seed(seed, {index, static_cast<std::uint64_t>(Stream::kScenario)}));
  return sample_scenario(grid, k, agents, rng);
}

TeamSettings TeamSettings::from_config(const SimLayerConfig& c) {
  TeamSettings s;
  s.sigma = c.sensing.sigma;
  s.rule = parse_recovery_rule(c.recovery.rule);
  s.cost.cell_size_m = c.cost.cell_size_m;
  s.cost.speed_mps = c.cost.speed_mps;
  s.cost.sensing_s = c.cost.sensing_s;
  s.agents = c.team.agents;
  s.p_drop = c.team.p_drop;
  s.delay_s = c.team.delay_s;
  return s;
}

TeamSimulator::TeamSimulator(const ActionTable& actions, TeamSettings settings)
    : actions_(actions), settings_(settings) {}

TeamEpisode::TeamEpisode(const ActionTable& actions, const TeamSettings& settings, const Scenario& scenario,
                         int max_measurements, std::uint64_t seed, TeamObserver* observer)
    : actions_(actions),
      settings_(settings),
      scenario_(scenario),
      max_measurements_(max_measurements),
      observer_(observer),
      team_(actions.grid().cells(), settings.sigma) {
  const int J = settings_.agents;
  if (static_cast<int>(scenario.starts.size()) != J || static_cast<int>(scenario.truth.size()) != actions_.grid().cells())
    throw std::invalid_argument("TeamSimulator: scenario does not match the grid or the team size");
  if (max_measurements < 0) throw std::invalid_argument("TeamEpisode: max_measurements must be >= 0");
  agents_.resize(static_cast<size_t>(J));
  for (int j = 0; j < J; ++j) {
    auto& a = agents_[static_cast<size_t>(j)];
    const auto uj = static_cast<std::uint64_t>(j);
    a.belief = KalmanBelief(actions.grid().cells(), settings_.sigma);
    a.position = scenario.starts[static_cast<size_t>(j)];
    a.policy_rng.reseed(derive_seed(seed, {uj, static_cast<std::uint64_t>(Stream::kPolicy)}));
    a.obs_rng.reseed(derive_seed(seed, {uj, static_cast<std::uint64_t>(Stream::kObservation)}));
    a.comms_rng.reseed(derive_seed(seed, {uj, static_cast<std::uint64_t>(Stream::kComms)}));
  }
  log_.reserve(static_cast<size_t>(max_measurements));
  result_.recovered.assign(static_cast<size_t>(max_measurements) + 1, 0);
  result_.team_cost_s.assign(static_cast<size_t>(max_measurements) + 1, 0.0);
  result_.recovered[0] = full_recovery(team_, scenario.truth, settings_.rule);
  if (result_.recovered[0]) {
    result_.first_recovery = 0;
    result_.cost_to_recovery_s = 0;
  }
  for (int j = 0; j < J && max_measurements_ > 0; ++j) deciding_.push_back(j);
  if (done()) finish();
}

const TeamEpisode::AgentState& TeamEpisode::agent_state(int agent) const {
  if (agent < 0 || agent >= settings_.agents)
    throw std::invalid_argument("agent " + std::to_string(agent) + " is not in the team (0.." +
                                std::to_string(settings_.agents - 1) + ")");
  return agents_[static_cast<size_t>(agent)];
}

AgentView TeamEpisode::view(int agent) const {
  const AgentState& a = agent_state(agent);
  return AgentView{actions_, a.belief, settings_.cost, agent, settings_.agents, a.position, a.free_at, T_};
}

void TeamEpisode::act(int action, double decision_s) {
  if (done()) throw std::invalid_argument("the episode is over: no agent decides any more");
  const int j = deciding_.front();
  auto& a = agents_[static_cast<size_t>(j)];
  if (action < 0 || action >= actions_.size())
    throw std::invalid_argument("agent " + std::to_string(j) + ": invalid action id " + std::to_string(action) +
                                " (valid: 0.." + std::to_string(actions_.size() - 1) + ")");
  deciding_.pop_front();
  a.decision_s = decision_s;
  result_.decision_s.push_back(decision_s);
  if (observer_) observer_->on_decision(view(j), action);
  a.action = action;
  a.from_cell = a.position;
  a.travel_s = settings_.cost.travel_s(actions_.grid(), a.position, actions_.action(action).cell);
  queue_.push({a.free_at + a.travel_s + settings_.cost.sensing_s, seq_++, j, -1});
  if (deciding_.empty()) run_until_an_agent_is_free();
}

void TeamEpisode::run_until_an_agent_is_free() {
  while (T_ < max_measurements_ && !queue_.empty()) {
    const Event ev = queue_.top();
    queue_.pop();
    now_ = ev.time;
    if (ev.measurement >= 0) {  // a teammate's measurement arrives
      const auto& m = log_[static_cast<size_t>(ev.measurement)];
      agents_[static_cast<size_t>(ev.agent)].belief.update(actions_.cells(m.action), m.y.data());
      continue;
    }
    measure(ev);
    if (settings_.stop_at_recovery && result_.first_recovery >= 0) break;
    if (T_ < max_measurements_) {
      agents_[static_cast<size_t>(ev.agent)].free_at = ev.time;
      deciding_.push_back(ev.agent);
      return;
    }
  }
  finish();
}

// Stopped at the first recovery: the rest of the curve is taken as recovered, at no more cost.
void TeamEpisode::finish() {
  for (int u = T_ + 1; u <= max_measurements_ && settings_.stop_at_recovery; ++u) {
    result_.recovered[static_cast<size_t>(u)] = 1;
    result_.team_cost_s[static_cast<size_t>(u)] = team_cost_;
  }
}

// The agent of `ev` completes its action: it measures, updates its own and the team belief,
// and broadcasts the measurement (dropped with p_drop, delivered after delay_s).
void TeamEpisode::measure(const Event& ev) {
  auto& a = agents_[static_cast<size_t>(ev.agent)];
  const CellSpan cells = actions_.cells(a.action);
  Measurement m{a.action, std::vector<double>(static_cast<size_t>(cells.size))};
  for (int k = 0; k < cells.size; ++k)
    m.y[static_cast<size_t>(k)] = scenario_.truth[static_cast<size_t>(cells[k])] + settings_.sigma * a.obs_rng.normal();
  const double step_cost = a.travel_s + settings_.cost.sensing_s;
  a.position = actions_.action(a.action).cell;
  a.cost_s += step_cost;
  a.belief.update(cells, m.y.data());
  team_.update(cells, m.y.data());
  team_cost_ += step_cost;
  ++T_;
  last_measured_ = ev.agent;
  const bool recovered = full_recovery(team_, scenario_.truth, settings_.rule);
  result_.recovered[static_cast<size_t>(T_)] = recovered;
  result_.team_cost_s[static_cast<size_t>(T_)] = team_cost_;
  if (recovered && result_.first_recovery < 0) {
    result_.first_recovery = T_;
    result_.cost_to_recovery_s = team_cost_;
  }
  log_.push_back(std::move(m));
  const int index = static_cast<int>(log_.size()) - 1;
  for (int i = 0; i < settings_.agents; ++i) {
    if (i == ev.agent) continue;
    const bool dropped = a.comms_rng.uniform() < settings_.p_drop;
    if (dropped) continue;
    if (settings_.delay_s == 0.0)
      agents_[static_cast<size_t>(i)].belief.update(cells, log_.back().y.data());
    else
      queue_.push({ev.time + settings_.delay_s, seq_++, i, index});
  }
  if (observer_) report(ev, a, cells, recovered);
}

void TeamEpisode::report(const Event& ev, const AgentState& a, const CellSpan& cells, bool recovered) const {
  StepRecord r;
  r.t = T_ - 1;
  r.agent = ev.agent;
  r.time_s = ev.time;
  r.action = a.action;
  r.from_cell = a.from_cell;
  r.cells = cells;
  r.y = log_.back().y.data();
  r.agent_belief = &a.belief;
  r.team_belief = &team_;
  r.recovered = recovered;
  r.travel_s = a.travel_s;
  r.sensing_s = settings_.cost.sensing_s;
  r.agent_cost_s = a.cost_s;
  r.team_cost_s = team_cost_;
  r.decision_s = a.decision_s;
  observer_->on_measurement(r);
}

EpisodeResult TeamSimulator::run(const Scenario& scenario, const std::vector<Policy*>& policies,
                                 int max_measurements, std::uint64_t seed, TeamObserver* observer) const {
  const int J = settings_.agents;
  if (static_cast<int>(policies.size()) != J)
    throw std::invalid_argument("TeamSimulator: expected one policy per agent (" + std::to_string(J) + "), got " +
                                std::to_string(policies.size()));
  TeamEpisode episode(actions_, settings_, scenario, max_measurements, seed, observer);
  while (!episode.done()) {
    const int j = episode.next_agent();
    const AgentView view = episode.view(j);
    const auto t0 = std::chrono::steady_clock::now();
    const int action = policies[static_cast<size_t>(j)]->decide(view, episode.policy_rng(j));
    const double decision_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (action < 0 || action >= actions_.size())
      throw std::logic_error("policy of agent " + std::to_string(j) + " returned invalid action id " +
                             std::to_string(action) + " (valid: 0.." + std::to_string(actions_.size() - 1) + ")");
    episode.act(action, decision_s);
  }
  return episode.result();
}

}  // namespace cdas
