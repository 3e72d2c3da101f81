"""Where does the learned ranker lose? Algorithm 1 with the search-value nu (J3 k4 sigma 0.35's
_search_nu config) is run with a negligible rollout term (planner.das.rollout_weight 1e-9), so that
it ranks as shipped while every decision also records the rollout value of each proposal's first
action (the hand-built ranker's score, Policy.last_plans()). Per decision: the distinct first
actions proposed, whether nu's pick has the fewest expected measurements among them, the regret of
its pick in expected measurements, and the rank correlation of nu with the rollout over the
proposals' first actions (each first action scored by its best plan); and how many of the
proposed first actions are among the 8 highest-EIG actions, the only first actions nu's training
windows showed it (the teacher's and 7 alternatives; ties broken by id).

  PYTHONPATH=build/python /usr/bin/python3 experiments/search_values/agreement.py [--trials 40] [--seed 1]
      [--config CONFIG] [--set key=value ...]
"""
import argparse

import numpy as np

import cdas

TOP = 8  # the shipped search-value nu's variants per window: the teacher's first action and 7 more of highest EIG


def ranks(x):
    order = np.argsort(x, kind="stable")
    r = np.empty(len(x))
    r[order] = np.arange(len(x))
    return r


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--config", default="configs/eval/8x8_J3k4_sigma0.35_search_nu.yaml")
    ap.add_argument("--trials", type=int, default=40)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--set", action="append", default=[], help="key=value, as cdas --set")
    a = ap.parse_args()
    config = cdas.load_config(a.config, a.set + ["planner.das.rollout_weight=1e-9"])
    env = cdas.Env(config, seed=a.seed)
    distinct, agree, regret, rho, spread = [], [], [], [], []
    in_top, best_in_top, pick_in_top = [], [], []
    sensed = None
    for trial in range(a.trials):
        obs, info = env.reset(options={"trial": trial})
        policies = {agent: cdas.make_policy("das", config) for agent in env.possible_agents}
        while not env.done:
            actions = {}
            for agent, o in obs.items():
                actions[agent] = policies[agent].decide(o)
                p = policies[agent].last_plans()
                first = p["actions"][:, 0]
                firsts = np.unique(first)
                r = np.array([p["rollout_measurements"][first == f][0] for f in firsts])
                s = np.array([p["scores"][first == f].max() for f in firsts])
                picked = r[np.searchsorted(firsts, first[p["best"]])]
                if sensed is None:
                    sensed = o.actions.sensed().astype(np.float64)
                eig = sensed @ o.bernoulli_gains.ravel()
                top = set(np.argsort(-eig, kind="stable")[:TOP].tolist())
                in_top.append(np.mean([f in top for f in firsts]))
                best_in_top.append(int(firsts[np.argmin(r)]) in top)
                pick_in_top.append(int(first[p["best"]]) in top)
                distinct.append(len(firsts))
                agree.append(picked == r.min())
                regret.append(picked - r.min())
                spread.append(r.max() - r.min())
                if len(firsts) > 2:
                    rho.append(np.corrcoef(ranks(s), ranks(-r))[0, 1])
            obs, *_ = env.step(actions)
    n = len(distinct)
    se = lambda x: np.std(x, ddof=1) / np.sqrt(len(x))
    print(f"{a.config} {' '.join(a.set)}, seed {a.seed}, {a.trials} trials, {n} decisions")
    print(f"| distinct first actions proposed | {np.mean(distinct):.1f} (median {np.median(distinct):.0f}) |")
    print(f"| nu picks the proposal the rollout ranks best | {100 * np.mean(agree):.1f}% |")
    print(f"| regret of nu's pick (expected measurements) | {np.mean(regret):.3f} ± {se(regret):.3f} |")
    print(f"| spread of the proposals' rollout values, best to worst | {np.mean(spread):.2f} |")
    print(f"| share of the proposed first actions among the {TOP} highest-EIG actions (nu's training alternatives) | {100 * np.mean(in_top):.1f}% |")
    print(f"| decisions whose rollout-best proposal is among them | {100 * np.mean(best_in_top):.1f}% |")
    print(f"| decisions whose nu pick is among them | {100 * np.mean(pick_in_top):.1f}% |")
    print(f"| rank correlation of nu with the rollout (decisions with > 2 first actions: {len(rho)}) | {np.mean(rho):.2f} ± {se(rho):.2f} |")


if __name__ == "__main__":
    main()
