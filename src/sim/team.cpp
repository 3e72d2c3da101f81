#include "sim/team.h"

#include <chrono>
#include <queue>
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

namespace {

struct Event {
  double time;
  std::uint64_t seq;
  int agent;        // who completes an action, or who receives a message
  int measurement;  // -1: action completion; otherwise index of the delivered measurement
  bool operator>(const Event& o) const { return time != o.time ? time > o.time : seq > o.seq; }
};

struct AgentState {
  KalmanBelief belief;
  int position = 0;
  double cost_s = 0;
  Rng policy_rng, obs_rng, comms_rng;
  int action = -1;
  int from_cell = 0;
  double travel_s = 0;
  double decision_s = 0;
};

struct Measurement {
  int action;
  std::vector<double> y;
};

}  // namespace

EpisodeResult TeamSimulator::run(const Scenario& scenario, const std::vector<Policy*>& policies,
                                 int max_measurements, std::uint64_t seed, TeamObserver* observer) const {
  const Grid& grid = actions_.grid();
  const int n = grid.cells();
  const int J = settings_.agents;
  if (static_cast<int>(policies.size()) != J)
    throw std::invalid_argument("TeamSimulator: expected one policy per agent (" + std::to_string(J) + "), got " +
                                std::to_string(policies.size()));
  if (static_cast<int>(scenario.starts.size()) != J || static_cast<int>(scenario.truth.size()) != n)
    throw std::invalid_argument("TeamSimulator: scenario does not match the grid or the team size");

  std::vector<AgentState> agents(static_cast<size_t>(J));
  for (int j = 0; j < J; ++j) {
    auto& a = agents[static_cast<size_t>(j)];
    const auto uj = static_cast<std::uint64_t>(j);
    a.belief = KalmanBelief(n, settings_.sigma);
    a.position = scenario.starts[static_cast<size_t>(j)];
    a.policy_rng.reseed(derive_seed(seed, {uj, static_cast<std::uint64_t>(Stream::kPolicy)}));
    a.obs_rng.reseed(derive_seed(seed, {uj, static_cast<std::uint64_t>(Stream::kObservation)}));
    a.comms_rng.reseed(derive_seed(seed, {uj, static_cast<std::uint64_t>(Stream::kComms)}));
  }
  KalmanBelief team(n, settings_.sigma);
  std::vector<Measurement> log;
  log.reserve(static_cast<size_t>(max_measurements));

  EpisodeResult result;
  result.recovered.assign(static_cast<size_t>(max_measurements) + 1, 0);
  result.team_cost_s.assign(static_cast<size_t>(max_measurements) + 1, 0.0);
  result.recovered[0] = full_recovery(team, scenario.truth, settings_.rule);
  if (result.recovered[0]) {
    result.first_recovery = 0;
    result.cost_to_recovery_s = 0;
  }

  std::priority_queue<Event, std::vector<Event>, std::greater<Event>> queue;
  std::uint64_t seq = 0;
  int T = 0;
  double team_cost = 0;

  auto decide = [&](int j, double now) {
    auto& a = agents[static_cast<size_t>(j)];
    const AgentView view{actions_, a.belief, settings_.cost, j, J, a.position, now, T};
    const auto t0 = std::chrono::steady_clock::now();
    const int action = policies[static_cast<size_t>(j)]->decide(view, a.policy_rng);
    a.decision_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    result.decision_s.push_back(a.decision_s);
    if (action < 0 || action >= actions_.size())
      throw std::logic_error("policy of agent " + std::to_string(j) + " returned invalid action id " +
                             std::to_string(action) + " (valid: 0.." + std::to_string(actions_.size() - 1) + ")");
    if (observer) observer->on_decision(view, action);
    a.action = action;
    a.from_cell = a.position;
    a.travel_s = settings_.cost.travel_s(grid, a.position, actions_.action(action).cell);
    queue.push({now + a.travel_s + settings_.cost.sensing_s, seq++, j, -1});
  };

  for (int j = 0; j < J && max_measurements > 0; ++j) decide(j, 0.0);

  while (T < max_measurements && !queue.empty()) {
    const Event ev = queue.top();
    queue.pop();
    auto& a = agents[static_cast<size_t>(ev.agent)];
    if (ev.measurement >= 0) {  // a teammate's measurement arrives
      const auto& m = log[static_cast<size_t>(ev.measurement)];
      a.belief.update(actions_.cells(m.action), m.y.data());
      continue;
    }
    const CellSpan cells = actions_.cells(a.action);
    Measurement m{a.action, std::vector<double>(static_cast<size_t>(cells.size))};
    for (int k = 0; k < cells.size; ++k)
      m.y[static_cast<size_t>(k)] =
          scenario.truth[static_cast<size_t>(cells[k])] + settings_.sigma * a.obs_rng.normal();
    const double step_cost = a.travel_s + settings_.cost.sensing_s;
    a.position = actions_.action(a.action).cell;
    a.cost_s += step_cost;
    a.belief.update(cells, m.y.data());
    team.update(cells, m.y.data());
    team_cost += step_cost;
    ++T;
    const bool recovered = full_recovery(team, scenario.truth, settings_.rule);
    result.recovered[static_cast<size_t>(T)] = recovered;
    result.team_cost_s[static_cast<size_t>(T)] = team_cost;
    if (recovered && result.first_recovery < 0) {
      result.first_recovery = T;
      result.cost_to_recovery_s = team_cost;
    }
    log.push_back(std::move(m));
    const int index = static_cast<int>(log.size()) - 1;
    for (int i = 0; i < J; ++i) {
      if (i == ev.agent) continue;
      const bool dropped = a.comms_rng.uniform() < settings_.p_drop;
      if (dropped) continue;
      if (settings_.delay_s == 0.0)
        agents[static_cast<size_t>(i)].belief.update(cells, log.back().y.data());
      else
        queue.push({ev.time + settings_.delay_s, seq++, i, index});
    }
    if (observer) {
      StepRecord r;
      r.t = T - 1;
      r.agent = ev.agent;
      r.time_s = ev.time;
      r.action = a.action;
      r.from_cell = a.from_cell;
      r.cells = cells;
      r.y = log.back().y.data();
      r.agent_belief = &a.belief;
      r.team_belief = &team;
      r.recovered = recovered;
      r.travel_s = a.travel_s;
      r.sensing_s = settings_.cost.sensing_s;
      r.agent_cost_s = a.cost_s;
      r.team_cost_s = team_cost;
      r.decision_s = a.decision_s;
      observer->on_measurement(r);
    }
    if (settings_.stop_at_recovery && result.first_recovery >= 0) break;
    if (T < max_measurements) decide(ev.agent, ev.time);
  }
  // Stopped at the first recovery: the rest of the curve is taken as recovered, at no more cost.
  for (int u = T + 1; u <= max_measurements && settings_.stop_at_recovery; ++u) {
    result.recovered[static_cast<size_t>(u)] = 1;
    result.team_cost_s[static_cast<size_t>(u)] = team_cost;
  }
  return result;
}

}  // namespace cdas
