"""Read cdas episodes, train a small PyTorch policy on them, and evaluate it against EIG.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/train_your_own.py

cdas generates EIG's episodes (an HDF5 file), read_episodes hands them over as numpy arrays, a
convolutional network learns EIG's choice from the belief (behaviour cloning, Debian's PyTorch), and
the trained network, wrapped as a Python policy, runs in cdas's own evaluator on the same trials as
EIG. The paired differences are printed.
"""
import argparse
import os

import numpy as np
import torch

import cdas

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--data-config", default="configs/data/8x8_sigma0.0625.yaml")
parser.add_argument("--eval-config", default="configs/eval/8x8_sigma0.0625.yaml")
parser.add_argument("--episodes", type=int, default=2000)
parser.add_argument("--epochs", type=int, default=8)
parser.add_argument("--trials", type=int, default=100)
parser.add_argument("--out", default="runs/train_your_own")
args = parser.parse_args()
torch.manual_seed(0)
torch.set_num_threads(1)
os.makedirs(args.out, exist_ok=True)

# 1. EIG's episodes, and the same as numpy arrays.
data = os.path.join(args.out, "eig.h5")
s = cdas.generate(args.data_config, out=data, episodes=args.episodes, overwrite=True)
e = cdas.read_episodes(data)
E, T = e["reward"].shape
R, C = e["info"]["rows"], e["info"]["cols"]
searching = e["recovered"][:, :T] == 0  # the decisions made before the targets were recovered
x = np.stack([e["mean"][:, :T], e["var"][:, :T]], axis=2)[searching]  # the belief before each step
y = e["action"][:, :, 3][searching]                                    # the action EIG took
print(f"{E} episodes x {T} steps of {e['info']['policy']} ({s['seconds']:.1f} s): {len(y)} decisions before recovery")

# 2. A small network that maps the belief to a distribution over the actions.
actions = cdas.Env(args.eval_config).actions
net = torch.nn.Sequential(
    torch.nn.Conv2d(2, 32, 3, padding=1), torch.nn.ReLU(),
    torch.nn.Conv2d(32, 32, 3, padding=1), torch.nn.ReLU(),
    torch.nn.Flatten(), torch.nn.Linear(32 * R * C, len(actions)))
opt = torch.optim.Adam(net.parameters(), lr=2e-3)
xs, ys = torch.from_numpy(x).float(), torch.from_numpy(y).long()
for epoch in range(args.epochs):
    order = torch.randperm(len(ys))
    total, right = 0.0, 0
    for i in range(0, len(ys), 256):
        idx = order[i:i + 256]
        logits = net(xs[idx])
        loss = torch.nn.functional.cross_entropy(logits, ys[idx])
        opt.zero_grad()
        loss.backward()
        opt.step()
        total += loss.item() * len(idx)
        right += int((logits.argmax(1) == ys[idx]).sum())
    print(f"epoch {epoch + 1}: loss {total / len(ys):.3f}, agrees with EIG on {right / len(ys):.1%} of the decisions")
net.eval()


# 3. The network as a cdas policy, run by the C++ evaluator.
class ClonedEig:
    def decide(self, obs):
        with torch.no_grad():
            state = torch.from_numpy(np.stack([obs.mean, obs.var])).float()[None]
            return int(net(state).argmax())


cdas.register_policy("cloned_eig", ClonedEig, "a CNN trained on EIG's episodes (examples/python/train_your_own.py)")
r = cdas.evaluate(args.eval_config, policies=["eig", "cloned_eig", "random"], trials=args.trials, reference="eig")
print(f"\n{args.trials} trials (seed {r['config']['seed']}), measurements to recovery (censored at "
      f"{r['max_measurements'] + 1}), paired against eig:")
for name, p in r["policies"].items():
    c, d = p["censored_measurements"], p.get("paired", {}).get("censored_measurements")
    paired = f"{d['mean']:+.2f} ± {d['se']:.2f}" if d and name != "eig" else "—"
    print(f"  {name:12s} {c['mean']:6.2f} ± {c['se']:.2f}   {paired}")
