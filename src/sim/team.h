// Event-driven, asynchronous team search in simulated seconds. Each agent's action ends after
// its travel and sensing time; it then broadcasts (x, y), each teammate receives it with
// probability 1 - p_drop after delay_s, and the agent decides its next action at once from its
// own belief, never waiting. T counts team measurements. A single agent is the J = 1 case.
#pragma once

#include <cstdint>
#include <deque>
#include <queue>
#include <utility>
#include <vector>

#include "core/rng.h"
#include "sim/policy.h"
#include "sim/actions.h"
#include "sim/belief.h"
#include "sim/cost.h"

namespace cdas {

struct SimLayerConfig;

// The hidden truth of one trial and where the agents start.
struct Scenario {
  std::vector<int> targets;          // k distinct cells
  std::vector<std::uint8_t> truth;   // beta as {0,1}, length n
  std::vector<int> starts;           // one cell per agent
};

Scenario sample_scenario(const Grid& grid, int k, int agents, Rng& rng);

struct TeamSettings {
  double sigma = 0.0625;
  RecoveryRule rule = RecoveryRule::kProbability;
  CostModel cost;
  int agents = 1;
  double p_drop = 0.0;
  double delay_s = 0.0;
  // End the episode at the first full recovery (the recovery curve is then 1 from there on).
  bool stop_at_recovery = false;

  static TeamSettings from_config(const SimLayerConfig& config);
};

// One completed measurement, as the observer sees it. The pointers are valid only during the
// callback; copy what you keep.
struct StepRecord {
  int t = 0;              // team measurement index, from 0
  int agent = 0;
  double time_s = 0;      // completion time
  int action = 0;
  int from_cell = 0;      // where the agent was when it decided
  CellSpan cells;
  const double* y = nullptr;
  const KalmanBelief* agent_belief = nullptr;  // after its own update
  const KalmanBelief* team_belief = nullptr;   // pooled over all team measurements so far
  bool recovered = false;                      // full recovery of the pooled estimate
  double travel_s = 0;
  double sensing_s = 0;
  double agent_cost_s = 0;  // that agent's total so far
  double team_cost_s = 0;   // sum over the team's completed actions
  double decision_s = 0;    // wall time the policy took to choose this action
};

class TeamObserver {
 public:
  virtual ~TeamObserver() = default;
  // Before an action starts: the deciding agent's view and its choice.
  virtual void on_decision(const AgentView& /*view*/, int /*action*/) {}
  virtual void on_measurement(const StepRecord& /*step*/) {}
};

struct EpisodeResult {
  std::vector<std::uint8_t> recovered;  // index T = 0..max: pooled full recovery after T measurements
  std::vector<double> team_cost_s;      // index T: total team cost of the first T measurements
  std::vector<double> decision_s;       // wall time of every decision
  int first_recovery = -1;              // smallest T with recovery, or -1
  double cost_to_recovery_s = -1;       // team_cost_s at first_recovery, or -1
};

// One episode, driven by its caller one decision at a time: TeamSimulator::run drives it with a
// policy per agent, and the Python Env drives it from Python. next_agent() is the agent that decides
// now (all agents in turn at time 0, then whichever is free first); act() starts its action, and the
// simulation then runs, through the deliveries of teammates' measurements, until the next agent is
// free. Every random stream is fixed by `seed`, so the same actions give the same episode.
class TeamEpisode {
 public:
  TeamEpisode(const ActionTable& actions, const TeamSettings& settings, const Scenario& scenario,
              int max_measurements, std::uint64_t seed, TeamObserver* observer = nullptr);

  bool done() const { return deciding_.empty(); }
  int next_agent() const { return done() ? -1 : deciding_.front(); }
  // Every agent free to decide, next_agent() first: all of them at time 0, one at a time after.
  const std::deque<int>& deciding() const { return deciding_; }
  AgentView view(int agent) const;
  Rng& policy_rng(int agent) { return agent_state(agent).policy_rng; }
  // Starts `action` for next_agent() (throws std::invalid_argument when the episode is over or the
  // id is not an action); `decision_s` is the wall time its choice took, for the result.
  void act(int action, double decision_s = 0);

  const KalmanBelief& belief(int agent) const { return agent_state(agent).belief; }
  const KalmanBelief& team_belief() const { return team_; }
  int position(int agent) const { return agent_state(agent).position; }
  double agent_cost_s(int agent) const { return agent_state(agent).cost_s; }
  int measurements() const { return T_; }
  int last_measured_agent() const { return last_measured_; }  // -1 before the first measurement
  double time_s() const { return now_; }
  double team_cost_s() const { return team_cost_; }
  const Scenario& scenario() const { return scenario_; }
  // The curves so far; once done(), with the tail of an episode stopped at its first recovery.
  const EpisodeResult& result() const { return result_; }

 private:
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
    double free_at = 0;  // when it decides next
  };
  struct Measurement {
    int action;
    std::vector<double> y;
  };

  const AgentState& agent_state(int agent) const;
  AgentState& agent_state(int agent) { return const_cast<AgentState&>(std::as_const(*this).agent_state(agent)); }
  void run_until_an_agent_is_free();
  void measure(const Event& ev);
  void report(const Event& ev, const AgentState& a, const CellSpan& cells, bool recovered) const;
  void finish();

  const ActionTable& actions_;
  TeamSettings settings_;
  Scenario scenario_;
  int max_measurements_;
  TeamObserver* observer_;
  std::vector<AgentState> agents_;
  KalmanBelief team_;
  std::vector<Measurement> log_;
  EpisodeResult result_;
  std::priority_queue<Event, std::vector<Event>, std::greater<Event>> queue_;
  std::deque<int> deciding_;  // agents free to decide, in the order they decide
  std::uint64_t seq_ = 0;
  int T_ = 0;  // team measurements so far
  int last_measured_ = -1;
  double team_cost_ = 0;
  double now_ = 0;
};

class TeamSimulator {
 public:
  TeamSimulator(const ActionTable& actions, TeamSettings settings);

  // Runs until `max_measurements` team measurements. policies[j] drives agent j; `seed` fixes
  // every random stream of the episode (observation noise, message drops, policy draws).
  EpisodeResult run(const Scenario& scenario, const std::vector<Policy*>& policies, int max_measurements,
                    std::uint64_t seed, TeamObserver* observer = nullptr) const;

  const TeamSettings& settings() const { return settings_; }

 private:
  const ActionTable& actions_;
  TeamSettings settings_;
};

// Seeded streams of an episode; also used by tools that replay parts of one.
enum class Stream : std::uint64_t { kPolicy = 1, kObservation = 2, kComms = 3, kScenario = 4 };

// Trial (or episode) `index` of `seed`: its scenario, and the seed of its streams for
// TeamSimulator::run or TeamEpisode. Every program that runs the trials of `cdas evaluate` or the
// episodes of `cdas generate` draws them here, so that trial i is the same everywhere.
Scenario indexed_scenario(const Grid& grid, int k, int agents, std::uint64_t seed, std::uint64_t index);
inline std::uint64_t indexed_episode_seed(std::uint64_t seed, std::uint64_t index) { return derive_seed(seed, {index}); }

}  // namespace cdas
