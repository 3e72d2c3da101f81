#include "policies/cast.h"

#include "core/limits.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "policies/policy_config.h"
#include "policies/builtin.h"

namespace cdas {

void pareto_front(const std::vector<Objectives>& p, std::vector<int>& front, std::vector<int>& order) {
  const int m = static_cast<int>(p.size());
  front.clear();
  if (m == 0) return;
  // p* = the lexicographic maximum (first objective, then second) is on the front, and it
  // dominates every point with a smaller-or-equal second objective except its duplicates. Only
  // the points above it in the second objective need sorting: O(m) plus a sort of those few.
  int star = 0;
  for (int i = 1; i < m; ++i) {
    const auto& a = p[static_cast<size_t>(i)];
    const auto& b = p[static_cast<size_t>(star)];
    if (a[0] > b[0] || (a[0] == b[0] && a[1] > b[1])) star = i;
  }
  const Objectives best = p[static_cast<size_t>(star)];
  order.clear();
  for (int i = 0; i < m; ++i) {
    const auto& q = p[static_cast<size_t>(i)];
    if (q[0] == best[0] && q[1] == best[1])
      front.push_back(i);
    else if (q[1] > best[1])
      order.push_back(i);
  }
  // Successive maxima: the next front point is the lexicographic maximum among the points above
  // the last one in the second objective; keep only the points above it and repeat. Linear scans
  // over a shrinking set win for short fronts; after a few rounds the rest is sorted and swept.
  Objectives top = best;
  for (int round = 0; round < 6 && !order.empty(); ++round) {
    int q = order[0];
    for (int idx : order) {
      const auto& a = p[static_cast<size_t>(idx)];
      const auto& b = p[static_cast<size_t>(q)];
      if (a[0] > b[0] || (a[0] == b[0] && a[1] > b[1])) q = idx;
    }
    top = p[static_cast<size_t>(q)];
    size_t kept = 0;
    for (int idx : order) {
      const auto& a = p[static_cast<size_t>(idx)];
      if (a[0] == top[0] && a[1] == top[1])
        front.push_back(idx);
      else if (a[1] > top[1])
        order[kept++] = idx;
    }
    order.resize(kept);
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const auto& pa = p[static_cast<size_t>(a)];
    const auto& pb = p[static_cast<size_t>(b)];
    return pa[0] != pb[0] ? pa[0] > pb[0] : (pa[1] != pb[1] ? pa[1] > pb[1] : a < b);
  });
  double best1 = top[1], best1_u0 = top[0];
  for (int idx : order) {
    const auto& q = p[static_cast<size_t>(idx)];
    // Every earlier point (and every front point so far) has a first objective >= q's.
    if (q[1] > best1) {
      front.push_back(idx);
      best1 = q[1];
      best1_u0 = q[0];
    } else if (q[1] == best1 && q[0] == best1_u0) {
      front.push_back(idx);  // identical to a front point
    }
  }
  std::sort(front.begin(), front.end());
}

CastOptions cast_options_from_config(const PolicyLayerConfig& c) {
  CastOptions o;
  o.depth = c.cast.depth;
  o.rollouts = c.cast.rollouts;
  o.exploration = c.cast.exploration;
  o.squared_error_reward = c.cast.reward == "squared_error";
  o.rollout_depth = c.cast.rollout_depth;
  o.weighted_root = c.cast.root == "weighted";
  o.root_weight = c.cast.root_weight;
  o.reuse_tree = c.cast.reuse_tree;
  o.sampler = parse_ts_sampler(c.ts.sampler);
  o.cut = parse_ts_cut(c.cast.cut);
  o.rule = parse_recovery_rule(c.recovery.rule);
  return o;
}

CastPolicy::CastPolicy(CastOptions options) : opt_(options), sampler_(options.sampler, options.cut) {
  // One node per simulation at most, in a vector that may double once more: refused before the
  // first decision rather than after hours of search.
  check_memory(2.0 * sizeof(Node) * static_cast<double>(opt_.rollouts),
               "cast's search tree (cast.rollouts = " + std::to_string(opt_.rollouts) + " nodes)", "fewer cast.rollouts");
}

int CastPolicy::new_node(int action, Rng& rng) {
  Node n;
  n.action = action;
  n.offset = static_cast<std::uint32_t>(rng.below(perm_.size()));
  nodes_.push_back(n);
  return static_cast<int>(nodes_.size()) - 1;
}

void CastPolicy::prepare_belief(const AgentView& view) {
  const KalmanBelief& b = view.belief;
  const int n = b.cells();
  sigma_ = b.sigma();
  sigma2_ = sigma_ * sigma_;
  mean_.assign(b.mean().data(), b.mean().data() + n);
  var_.assign(b.var().data(), b.var().data() + n);
  log_odds_.resize(static_cast<size_t>(n));
  mismatches_ = 0;
  sq_error_ = 0;
  for (int i = 0; i < n; ++i) {
    const size_t u = static_cast<size_t>(i);
    log_odds_[u] = b.log_odds(i);
    mismatches_ += (log_odds_[u] > 0.0) != (sample_[u] > 0.5);
    sq_error_ += (sample_[u] - mean_[u]) * (sample_[u] - mean_[u]);
  }
  journal_.clear();
}

void CastPolicy::observe(int cell, double y) {
  const size_t u = static_cast<size_t>(cell);
  journal_.push_back({cell, mean_[u], var_[u], log_odds_[u]});
  const bool truth = sample_[u] > 0.5;
  const bool before = log_odds_[u] > 0.0;
  const double old_err = (sample_[u] - mean_[u]) * (sample_[u] - mean_[u]);
  const double g = var_[u] / (var_[u] + sigma2_);
  mean_[u] += g * (y - mean_[u]);
  var_[u] *= (1.0 - g);
  log_odds_[u] += (y - 0.5) / sigma2_;
  const bool after = log_odds_[u] > 0.0;
  mismatches_ += static_cast<int>(after != truth) - static_cast<int>(before != truth);
  sq_error_ += (sample_[u] - mean_[u]) * (sample_[u] - mean_[u]) - old_err;
}

void CastPolicy::undo(std::size_t mark) {
  while (journal_.size() > mark) {
    const Saved s = journal_.back();
    journal_.pop_back();
    const size_t u = static_cast<size_t>(s.cell);
    const bool truth = sample_[u] > 0.5;
    const bool now = log_odds_[u] > 0.0;
    mismatches_ += static_cast<int>((s.log_odds > 0.0) != truth) - static_cast<int>(now != truth);
    sq_error_ += (sample_[u] - s.mean) * (sample_[u] - s.mean) - (sample_[u] - mean_[u]) * (sample_[u] - mean_[u]);
    mean_[u] = s.mean;
    var_[u] = s.var;
    log_odds_[u] = s.log_odds;
  }
}

Objectives CastPolicy::step(const AgentView& view, int action, int& position, Rng& rng) {
  const ActionTable& t = view.actions;
  const int cell = t.action(action).cell;
  const double cost = view.cost.action_s(t.grid(), position, cell);
  position = cell;
  for (int c : t.cells(action)) observe(c, sample_[static_cast<size_t>(c)] + sigma_ * rng.normal());
  double reward;
  if (opt_.squared_error_reward) {
    reward = -sq_error_;
  } else if (opt_.rule == RecoveryRule::kProbability) {
    reward = mismatches_ == 0 ? 1.0 : -1.0;
  } else {
    const double half = 0.5 * *std::max_element(mean_.begin(), mean_.end());
    bool ok = true;
    for (size_t i = 0; i < mean_.size() && ok; ++i) ok = (mean_[i] > half) == (sample_[i] > 0.5);
    reward = ok ? 1.0 : -1.0;
  }
  return {reward, -cost};
}

int CastPolicy::select_child(int node, Rng& rng) {
  const Node& parent = nodes_[static_cast<size_t>(node)];
  children_.clear();
  bounds_.clear();
  double scale0 = 0, scale1 = 0;
  for (int c = parent.first_child; c >= 0; c = nodes_[static_cast<size_t>(c)].next_sibling) {
    const Node& ch = nodes_[static_cast<size_t>(c)];
    children_.push_back(c);
    scale0 = std::max(scale0, std::abs(ch.mean[0]));
    scale1 = std::max(scale1, std::abs(ch.mean[1]));
  }
  // Pareto-UCB (Chen & Liu): mean + w * max|mean| * sqrt((4 ln N + ln D) / (2 n)), D = 2.
  // An objective whose means are all 0 gets no bonus, so it cannot keep rarely visited children
  // on the front (with zero costs this reduces to plain UCB on the reward).
  const double root_term = std::sqrt(4.0 * std::log(static_cast<double>(parent.visits)) + std::log(2.0));
  scale0 *= opt_.exploration * root_term;
  scale1 *= opt_.exploration * root_term;
  for (int c : children_) {
    const Node& ch = nodes_[static_cast<size_t>(c)];
    bounds_.push_back({ch.mean[0] + scale0 * ch.inv_sqrt_2n, ch.mean[1] + scale1 * ch.inv_sqrt_2n});
  }
  pareto_front(bounds_, front_, order_);
  return children_[static_cast<size_t>(front_[rng.below(front_.size())])];
}

void CastPolicy::simulate(const AgentView& view, Rng& rng) {
  const int A = view.actions.size();
  const std::size_t mark = journal_.size();
  int position = view.position;
  int node = 0;
  path_.clear();
  edges_.clear();
  int depth = 0;
  while (depth < opt_.depth) {
    Node& cur = nodes_[static_cast<size_t>(node)];
    int child;
    if (cur.expanded < A) {  // unvisited actions first
      const int action = perm_[(cur.offset + static_cast<std::uint32_t>(cur.expanded)) % static_cast<std::uint32_t>(A)];
      ++cur.expanded;
      const int prev_first = cur.first_child;
      child = new_node(action, rng);  // may reallocate: `cur` is not used after this
      nodes_[static_cast<size_t>(child)].next_sibling = prev_first;
      nodes_[static_cast<size_t>(node)].first_child = child;
      path_.push_back(child);
      edges_.push_back(step(view, action, position, rng));
      ++depth;
      break;
    }
    child = select_child(node, rng);
    path_.push_back(child);
    edges_.push_back(step(view, nodes_[static_cast<size_t>(child)].action, position, rng));
    node = child;
    ++depth;
  }
  // Past the tree: random default policy up to depth + rollout_depth.
  Objectives tail{0.0, 0.0};
  for (int d = depth; d < opt_.depth + opt_.rollout_depth; ++d) {
    const Objectives e = step(view, static_cast<int>(rng.below(static_cast<std::uint64_t>(A))), position, rng);
    tail[0] += e[0];
    tail[1] += e[1];
  }
  Objectives ret = tail;
  for (int k = static_cast<int>(path_.size()) - 1; k >= 0; --k) {
    ret[0] += edges_[static_cast<size_t>(k)][0];
    ret[1] += edges_[static_cast<size_t>(k)][1];
    Node& n = nodes_[static_cast<size_t>(path_[static_cast<size_t>(k)])];
    n.sum[0] += ret[0];
    n.sum[1] += ret[1];
    ++n.visits;
    n.mean = {n.sum[0] / n.visits, n.sum[1] / n.visits};
    n.inv_sqrt_2n = 1.0 / std::sqrt(2.0 * n.visits);
  }
  nodes_[0].sum[0] += ret[0];
  nodes_[0].sum[1] += ret[1];
  ++nodes_[0].visits;
  undo(mark);
}

int CastPolicy::choose_root_action(Rng& rng) {
  children_.clear();
  bounds_.clear();
  for (int c = nodes_[0].first_child; c >= 0; c = nodes_[static_cast<size_t>(c)].next_sibling) {
    const Node& ch = nodes_[static_cast<size_t>(c)];
    if (ch.visits == 0) continue;
    children_.push_back(c);
    bounds_.push_back({ch.sum[0] / ch.visits, ch.sum[1] / ch.visits});
  }
  int pick;
  if (opt_.weighted_root) {
    // The children are in reverse creation order; ties go to a uniform random maximiser.
    ArgmaxTies best(rng);
    for (size_t i = 0; i < children_.size(); ++i) best.offer(static_cast<int>(i), bounds_[i][0] + opt_.root_weight * bounds_[i][1]);
    pick = children_[static_cast<size_t>(best.best())];
  } else {
    pareto_front(bounds_, front_, order_);
    pick = children_[static_cast<size_t>(front_[rng.below(front_.size())])];
  }
  last_child_ = pick;
  return nodes_[static_cast<size_t>(pick)].action;
}

void CastPolicy::reroot(int child) {
  // Copies the subtree under `child` into a fresh arena with `child` as the root.
  std::vector<Node> fresh;
  fresh.reserve(nodes_.capacity());
  std::vector<std::pair<int, int>> stack{{child, 0}};
  fresh.push_back(nodes_[static_cast<size_t>(child)]);
  fresh[0].next_sibling = -1;
  fresh[0].action = -1;
  while (!stack.empty()) {
    auto [old_index, new_index] = stack.back();
    stack.pop_back();
    int prev_new = -1;
    for (int c = nodes_[static_cast<size_t>(old_index)].first_child; c >= 0; c = nodes_[static_cast<size_t>(c)].next_sibling) {
      Node copy = nodes_[static_cast<size_t>(c)];
      copy.first_child = -1;
      copy.next_sibling = -1;
      fresh.push_back(copy);
      const int idx = static_cast<int>(fresh.size()) - 1;
      if (prev_new < 0)
        fresh[static_cast<size_t>(new_index)].first_child = idx;
      else
        fresh[static_cast<size_t>(prev_new)].next_sibling = idx;
      prev_new = idx;
      stack.push_back({c, idx});
    }
  }
  nodes_.swap(fresh);
}

int CastPolicy::decide_with_sample(const AgentView& view, const std::vector<double>& sample, Rng& rng) {
  const int A = view.actions.size();
  if (static_cast<int>(perm_.size()) != A) {
    perm_.resize(static_cast<size_t>(A));
    std::iota(perm_.begin(), perm_.end(), 0);
    shuffle(perm_, rng);
    last_child_ = -1;
    nodes_.clear();
  }
  if (&sample != &sample_) sample_.assign(sample.begin(), sample.end());
  prepare_belief(view);
  const bool reuse = opt_.reuse_tree && last_child_ > 0 && last_child_ < static_cast<int>(nodes_.size());
  if (reuse) {
    reroot(last_child_);
  } else {
    nodes_.clear();
    nodes_.reserve(static_cast<size_t>(opt_.rollouts) + 2);
    new_node(-1, rng);
  }
  for (int r = 0; r < opt_.rollouts; ++r) simulate(view, rng);
  return choose_root_action(rng);
}

int CastPolicy::decide(const AgentView& view, Rng& rng) {
  sampler_.sample(view.belief, rng, drawn_);
  return decide_with_sample(view, drawn_, rng);
}

std::vector<CastPolicy::ChildStats> CastPolicy::root_children() const {
  std::vector<ChildStats> out;
  if (nodes_.empty()) return out;
  for (int c = nodes_[0].first_child; c >= 0; c = nodes_[static_cast<size_t>(c)].next_sibling) {
    const Node& ch = nodes_[static_cast<size_t>(c)];
    out.push_back({ch.action, ch.visits,
                   ch.visits ? Objectives{ch.sum[0] / ch.visits, ch.sum[1] / ch.visits} : Objectives{0.0, 0.0}});
  }
  std::sort(out.begin(), out.end(), [](const ChildStats& a, const ChildStats& b) { return a.action < b.action; });
  return out;
}

void register_cast_policy(PolicyRegistry& registry) {
  registry.add("cast", "Pareto MCTS with a Thompson sample as the simulated truth (cast.*)",
               [](const PolicyContext& ctx) { return std::make_unique<CastPolicy>(cast_options_from_config(ctx.config_as<PolicyLayerConfig>())); });
}

}  // namespace cdas
