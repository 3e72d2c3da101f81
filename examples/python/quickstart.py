"""Step an 8x8 search by hand, then compare EIG with a policy written in ten lines of numpy.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/quickstart.py
"""
import argparse

import numpy as np

import cdas

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--config", default="configs/eval/8x8_sigma0.0625.yaml")
parser.add_argument("--trials", type=int, default=100)
args = parser.parse_args()

# 1. One search, stepped by hand with the C++ EIG policy.
config = cdas.load_config(args.config)
env = cdas.Env(config, seed=0)
obs, info = env.reset()
eig = cdas.make_policy("eig", config)
print(f"{env.actions.rows}x{env.actions.cols} grid, {len(env.actions)} actions, "
      f"targets at cells {env.unwrapped_truth()['targets']} (hidden from the policy)")
terminated = False
while not env.done:
    action = eig.decide(obs)
    obs, reward, terminated, truncated, info = env.step(action)
    print(f"  measurement {info['measurements']:2d}: {env.actions.describe(action):28s} "
          f"most likely cell {int(obs.probability.argmax()):2d} (p = {obs.probability.max():.2f})")
print("recovered" if terminated else "not recovered", f"after {info['measurements']} measurements")


# 2. A policy in numpy: look where the belief is most uncertain, discounted by the walk there.
class UncertainNearby:
    def decide(self, obs):
        a = obs.actions
        sensed = a.sensed()                                    # [actions, cells], 0/1
        where = np.array([a.cell(i) for i in range(len(a))])
        walk = np.hypot(where // a.cols - obs.position // a.cols, where % a.cols - obs.position % a.cols)
        score = sensed @ obs.var.ravel() / (1.0 + 0.1 * walk)
        best = np.flatnonzero(score >= score.max() - 1e-12)    # ties broken by the agent's stream
        return int(best[obs.rng.below(len(best))])


cdas.register_policy("uncertain_nearby", UncertainNearby, "most uncertain cells, discounted by the walk")

# 3. Both on the same trials, paired against EIG, as `cdas evaluate` runs them.
r = cdas.evaluate(config, policies=["eig", "uncertain_nearby"], trials=args.trials, reference="eig")
print(f"\n{args.trials} trials (seed {r['config']['seed']}), measurements to recovery, censored at "
      f"{r['max_measurements'] + 1}:")
for name, p in r["policies"].items():
    c = p["censored_measurements"]
    line = f"  {name:18s} {c['mean']:6.2f} ± {c['se']:.2f}"
    if name != "eig":
        d = p["paired"]["censored_measurements"]
        line += f"   paired minus eig: {d['mean']:+.2f} ± {d['se']:.2f}"
    print(line)
