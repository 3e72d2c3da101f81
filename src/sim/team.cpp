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

// One episode in progress: every agent's state, the team belief, the measurements so far and the
// event queue of action completions and deliveries.
class EpisodeRun {
 public:
  EpisodeRun(const ActionTable& actions, const TeamSettings& settings, const Scenario& scenario,
             const std::vector<Policy*>& policies, int max_measurements, std::uint64_t seed, TeamObserver* observer)
      : actions_(actions),
        settings_(settings),
        scenario_(scenario),
        policies_(policies),
        max_measurements_(max_measurements),
        observer_(observer),
        team_(actions.grid().cells(), settings.sigma) {
    const int J = settings_.agents;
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
  }

  EpisodeResult run() {
    for (int j = 0; j < settings_.agents && max_measurements_ > 0; ++j) decide(j, 0.0);
    while (T_ < max_measurements_ && !queue_.empty()) {
      const Event ev = queue_.top();
      queue_.pop();
      if (ev.measurement >= 0) {  // a teammate's measurement arrives
        const auto& m = log_[static_cast<size_t>(ev.measurement)];
        agents_[static_cast<size_t>(ev.agent)].belief.update(actions_.cells(m.action), m.y.data());
        continue;
      }
      measure(ev);
      if (settings_.stop_at_recovery && result_.first_recovery >= 0) break;
      if (T_ < max_measurements_) decide(ev.agent, ev.time);
    }
    // Stopped at the first recovery: the rest of the curve is taken as recovered, at no more cost.
    for (int u = T_ + 1; u <= max_measurements_ && settings_.stop_at_recovery; ++u) {
      result_.recovered[static_cast<size_t>(u)] = 1;
      result_.team_cost_s[static_cast<size_t>(u)] = team_cost_;
    }
    return std::move(result_);
  }

 private:
  // Agent j chooses its next action at time `now`; its completion is queued.
  void decide(int j, double now) {
    auto& a = agents_[static_cast<size_t>(j)];
    const AgentView view{actions_, a.belief, settings_.cost, j, settings_.agents, a.position, now, T_};
    const auto t0 = std::chrono::steady_clock::now();
    const int action = policies_[static_cast<size_t>(j)]->decide(view, a.policy_rng);
    a.decision_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    result_.decision_s.push_back(a.decision_s);
    if (action < 0 || action >= actions_.size())
      throw std::logic_error("policy of agent " + std::to_string(j) + " returned invalid action id " +
                             std::to_string(action) + " (valid: 0.." + std::to_string(actions_.size() - 1) + ")");
    if (observer_) observer_->on_decision(view, action);
    a.action = action;
    a.from_cell = a.position;
    a.travel_s = settings_.cost.travel_s(actions_.grid(), a.position, actions_.action(action).cell);
    queue_.push({now + a.travel_s + settings_.cost.sensing_s, seq_++, j, -1});
  }

  // The agent of `ev` completes its action: it measures, updates its own and the team belief,
  // and broadcasts the measurement (dropped with p_drop, delivered after delay_s).
  void measure(const Event& ev) {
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

  void report(const Event& ev, const AgentState& a, const CellSpan& cells, bool recovered) const {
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

  const ActionTable& actions_;
  const TeamSettings& settings_;
  const Scenario& scenario_;
  const std::vector<Policy*>& policies_;
  const int max_measurements_;
  TeamObserver* observer_;
  std::vector<AgentState> agents_;
  KalmanBelief team_;
  std::vector<Measurement> log_;
  EpisodeResult result_;
  std::priority_queue<Event, std::vector<Event>, std::greater<Event>> queue_;
  std::uint64_t seq_ = 0;
  int T_ = 0;  // team measurements so far
  double team_cost_ = 0;
};

}  // namespace

EpisodeResult TeamSimulator::run(const Scenario& scenario, const std::vector<Policy*>& policies,
                                 int max_measurements, std::uint64_t seed, TeamObserver* observer) const {
  const int J = settings_.agents;
  if (static_cast<int>(policies.size()) != J)
    throw std::invalid_argument("TeamSimulator: expected one policy per agent (" + std::to_string(J) + "), got " +
                                std::to_string(policies.size()));
  if (static_cast<int>(scenario.starts.size()) != J || static_cast<int>(scenario.truth.size()) != actions_.grid().cells())
    throw std::invalid_argument("TeamSimulator: scenario does not match the grid or the team size");
  return EpisodeRun(actions_, settings_, scenario, policies, max_measurements, seed, observer).run();
}

}  // namespace cdas
