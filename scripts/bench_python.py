#!/usr/bin/env python3
"""The cost of driving cdas from Python (a benchmark, not a test).

    PYTHONPATH=build/python /usr/bin/python3 scripts/bench_python.py [--steps 200000] [--reps 5]

It reports, on one 8x8 search (configs/eval/8x8_sigma0.0625.yaml, J = 1):
  1. env.step: Python's Env.step with precomputed actions, against the same decisions stepped by the
     C++ TeamEpisode alone (the same episodes and actions); the difference is the binding's overhead.
  2. EIG decisions per second through Python: make_policy("eig").decide(obs) then env.step.
  3. The same search loop in the style of the NATS Python code: the Kalman belief updated with numpy
     in Python and the Gaussian EIG computed with numpy every step (random targets, one agent, the same
     grid, sensing wedges and noise), against item 2.
Each figure is the mean ± stddev over --reps repetitions after one warm-up.
"""
import argparse
import statistics
import sys
import time

import numpy as np

import cdas
from cdas import _core


def timed(fn, reps):
    fn()  # warm-up
    out = []
    for _ in range(reps):
        t0 = time.perf_counter()
        n = fn()
        out.append((time.perf_counter() - t0) / n)
    return statistics.mean(out), (statistics.stdev(out) if len(out) > 1 else 0.0)


def main():
    ap = argparse.ArgumentParser(description="Python binding overhead")
    ap.add_argument("--config", default="configs/eval/8x8_sigma0.0625.yaml")
    ap.add_argument("--steps", type=int, default=200000)
    ap.add_argument("--decisions", type=int, default=20000)
    ap.add_argument("--reps", type=int, default=5)
    args = ap.parse_args()
    config = cdas.load_config(args.config)
    env = cdas.Env(config, seed=0)
    rng = np.random.default_rng(0)
    actions = [int(a) for a in rng.integers(len(env.actions), size=4096)]

    def python_steps():
        env.reset(seed=0)
        k = 0
        for i in range(args.steps):
            if env.done:
                env.reset()
            env.step(actions[k % len(actions)])
            k += 1
        return args.steps

    def cpp_steps():
        _core._time_cpp_steps(config, 0, args.steps, actions)
        return args.steps

    py_step, py_sd = timed(python_steps, args.reps)
    cpp_step, cpp_sd = timed(cpp_steps, args.reps)

    eig = cdas.make_policy("eig", config)

    def eig_loop():
        obs, _ = env.reset(seed=0)
        for _ in range(args.decisions):
            if env.done:
                obs, _ = env.reset()
            obs, *_ = env.step(eig.decide(obs))
        return args.decisions

    eig_s, eig_sd = timed(eig_loop, args.reps)

    # The NATS style: belief arrays in numpy, updated and scored in Python each step.
    sensed = env.actions.sensed().astype(np.float64)
    sigma = config.to_dict()["sensing"]["sigma"]
    n = sensed.shape[1]

    def numpy_loop():
        g = np.random.default_rng(1)
        mean, var = np.zeros(n), np.ones(n)
        truth = np.zeros(n)
        truth[g.integers(n)] = 1.0
        for t in range(args.decisions):
            if t % 40 == 0:
                mean[:], var[:] = 0.0, 1.0
                truth[:] = 0.0
                truth[g.integers(n)] = 1.0
            score = sensed @ (0.5 * np.log1p(var / sigma ** 2))
            a = int(np.argmax(score))
            cells = sensed[a] > 0
            y = truth[cells] + sigma * g.standard_normal(int(cells.sum()))
            gain = var[cells] / (var[cells] + sigma ** 2)
            mean[cells] += gain * (y - mean[cells])
            var[cells] *= 1.0 - gain
        return args.decisions

    np_s, np_sd = timed(numpy_loop, args.reps)

    us = 1e6
    print(f"cdas Python binding, {args.config} ({len(env.actions)} actions), {args.reps} reps after a warm-up\n")
    print("| what | per step (µs) |")
    print("|---|---|")
    print(f"| env.step from Python (precomputed actions) | {py_step * us:.2f} ± {py_sd * us:.2f} |")
    print(f"| the same steps in C++ alone (TeamEpisode) | {cpp_step * us:.2f} ± {cpp_sd * us:.2f} |")
    print(f"| overhead of the binding | {(py_step - cpp_step) * us:.2f} |")
    print(f"| EIG decision + step through Python | {eig_s * us:.2f} ± {eig_sd * us:.2f} ({1 / eig_s:,.0f} decisions/s) |")
    print(f"| numpy belief update + numpy EIG in Python (NATS style) | {np_s * us:.2f} ± {np_sd * us:.2f} ({1 / np_s:,.0f} decisions/s) |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
