"""The Python package against the C++ it binds (run by ctest: PythonPackage*)."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import cdas

ROOT = os.environ["CDAS_SOURCE_DIR"]
CDAS_BIN = os.environ["CDAS_BIN"]
CONFIG_8X8 = os.path.join(ROOT, "configs/eval/8x8_sigma0.0625.yaml")
CONFIG_J3 = os.path.join(ROOT, "configs/eval/8x8_J3k4_sigma0.0625_lossy.yaml")


def cpp_trace(tmp_path, config, policy, trials, extra=()):
    out = tmp_path / f"ev_{policy}"
    trace = tmp_path / f"{policy}.trace.jsonl"
    subprocess.run([CDAS_BIN, "evaluate", "-q", "--config", config, "--set", f"eval.policies=[{policy}]",
                    "--set", f"eval.trials={trials}", "--set", "eval.stop_at_recovery=true", "--set", "eval.plots=false",
                    "--set", f"eval.out_dir={out}", "--trace", str(trace), *extra], check=True, cwd=ROOT)
    lines = [json.loads(l) for l in trace.read_text().splitlines()]
    lines = [l for l in lines if l["type"] == "measurement"]
    return [[l for l in lines if l["trial"] == t] for t in range(trials)]


@pytest.mark.parametrize("config,policy", [(CONFIG_8X8, "eig"), (CONFIG_8X8, "ts"), (CONFIG_J3, "eig")])
def test_env_steps_equal_the_simulators_trace(tmp_path, config, policy):
    trials = 4
    expected = cpp_trace(tmp_path, config, policy, trials)
    env = cdas.Env(config, seed=0)
    cfg = env.config
    for trial in range(trials):
        obs, info = env.reset()
        assert env.trial == trial
        policies = {j: cdas.make_policy(policy, cfg) for j in env.possible_agents}
        chosen = {}  # each agent's action in progress
        got = []
        while not env.done:
            if env.num_agents == 1:
                chosen[0] = policies[0].decide(obs)
                obs, reward, terminated, truncated, info = env.step(chosen[0])
            else:
                actions = {j: policies[j].decide(o) for j, o in obs.items()}
                chosen.update(actions)
                obs, rewards, terms, truncs, infos = env.step(actions)
                info = infos[0]
                terminated = terms[0]
            got.append((info["agent"], chosen[info["agent"]], env.observe(info["agent"]), info))
        assert len(got) == len(expected[trial])
        for (agent, action, o, info), line in zip(got, expected[trial]):
            assert agent == line["agent"]
            a = env.actions
            assert (a.cell(action) // a.cols, a.cell(action) % a.cols, a.direction(action)) == \
                (line["action"]["row"], line["action"]["col"], line["action"]["dir"])
            assert a.cells(action) == line["cells"]
            assert info["time_s"] == pytest.approx(line["time_s"], abs=1e-12)
            np.testing.assert_allclose(o.mean.ravel(), line["mean"], rtol=0, atol=1e-12)
            np.testing.assert_allclose(o.var.ravel(), line["var"], rtol=0, atol=1e-12)
            assert info["measurements"] == line["t"] + 1
            # The measuring agent stands where it sensed.
            assert (o.position // o.actions.cols, o.position % o.actions.cols) == (line["action"]["row"], line["action"]["col"])
        assert got[-1][3]["recovered"] == expected[trial][-1]["recovered"]
        assert terminated == expected[trial][-1]["recovered"]


def random_beliefs(env, rng, count, max_looks):
    """`count` beliefs of `env`'s episodes, each after a random number of random looks (below
    `max_looks`) that did not end its episode."""
    produced = 0
    while produced < count:
        obs, _ = env.reset()
        for _ in range(int(rng.integers(0, max_looks))):
            if env.done:
                break
            obs, *_ = env.step(int(rng.integers(len(env.actions))))
        if env.done:
            continue
        yield obs
        produced += 1


def numpy_eig_scores(obs):
    gain = 0.5 * np.log1p(obs.var.ravel() / obs.sigma ** 2)
    return obs.actions.sensed().astype(np.float64) @ gain


def test_a_numpy_eig_chooses_as_the_cpp_eig_on_1000_beliefs():
    config = cdas.load_config(CONFIG_8X8, {"eig.travel_weight": 0.0, "eval.max_measurements": 25})
    env = cdas.Env(config, seed=3)
    eig = cdas.make_policy("eig", config)
    for obs in random_beliefs(env, np.random.default_rng(0), 1000, 20):
        scores = numpy_eig_scores(obs)
        best = scores.max()
        chosen = eig.decide(obs)
        assert scores[chosen] >= best - 1e-12 * abs(best), (scores[chosen], best)


def numpy_bernoulli_eig_scores(obs, points=801):
    """Each action's observation-aware EIG: per cell, the mutual information between its target
    indicator and y = indicator + sigma * N(0, 1), by quadrature."""
    p, sigma = np.asarray(obs.probability).ravel(), obs.sigma
    y = np.linspace(-8 * sigma, 1 + 8 * sigma, points)
    n0, n1 = (np.exp(-0.5 * ((y - m) / sigma) ** 2) / (sigma * np.sqrt(2 * np.pi)) for m in (0.0, 1.0))
    f = p[:, None] * n1 + (1 - p[:, None]) * n0
    gain = -(f * np.log(np.maximum(f, 1e-300))).sum(1) * (y[1] - y[0]) - 0.5 * np.log(2 * np.pi * np.e * sigma ** 2)
    return obs.actions.sensed().astype(np.float64) @ gain


def test_one_eig_bernoulli_reused_across_episodes_chooses_as_the_closed_form():
    config = cdas.load_config(os.path.join(ROOT, "configs/eval/8x8_sigma0.35.yaml"), {"eval.max_measurements": 25})
    env = cdas.Env(config, seed=3)
    eig = cdas.make_policy("eig_bernoulli", config)
    for obs in random_beliefs(env, np.random.default_rng(0), 200, 15):
        scores = numpy_bernoulli_eig_scores(obs)
        np.testing.assert_allclose(obs.actions.sensed() @ obs.bernoulli_gains.ravel(), scores, rtol=1e-9, atol=1e-12)
        chosen = eig.decide(obs)
        assert scores[chosen] >= scores.max() * (1 - 1e-9), (scores[chosen], scores.max())


class PyRandom:
    def decide(self, obs):
        return obs.rng.below(len(obs.actions))


def test_a_python_random_evaluated_by_cdas_equals_the_cpp_random():
    cdas.register_policy("py_random", PyRandom, "random, written in Python")
    assert cdas.policy_names()["py_random"] == "random, written in Python"
    calls = []
    r = cdas.evaluate(CONFIG_8X8, policies=["random", "py_random"], trials=12, threads=2, reference="random",
                      progress=lambda done, total: calls.append((done, total)))
    assert calls[-1] == (24, 24) and len(calls) == 24
    a, b = r["policies"]["random"], r["policies"]["py_random"]
    without_times = lambda p: [{k: v for k, v in t.items() if k != "decision_s"} for t in p["trials"]]
    assert without_times(a) == without_times(b)
    assert b["paired"]["censored_measurements"]["mean"] == 0.0 and b["paired"]["censored_measurements"]["count"] == 12


def test_every_registered_policy_is_listed_and_search_policies_run_from_python():
    names = cdas.policy_names()
    for n in ["random", "eig", "eig_bernoulli", "ts", "cast", "eig_rollout", "das", "cdas", "iql", "diffusion_policy", "diffuser"]:
        assert n in names and names[n]
    env = cdas.Env(CONFIG_8X8, seed=0, overrides={"cast.rollouts": 8})
    obs, info = env.reset()
    for name in ["cast", "das"]:
        a = cdas.make_policy(name, env.config).decide(obs)
        assert 0 <= a < len(env.actions)


def test_configs_round_trip_and_bad_keys_raise_the_clis_message():
    c = cdas.load_config(CONFIG_8X8, {"eval.trials": 7, "eval.policies": ["eig", "ts"]})
    d = c.to_dict()
    assert d["eval"]["trials"] == 7 and d["eval"]["policies"] == ["eig", "ts"] and d["grid"]["rows"] == 8
    assert cdas.parse_config(c.to_yaml()).to_dict() == d
    with pytest.raises(ValueError) as e:
        cdas.load_config(CONFIG_8X8, {"grid.colls": 8})
    cli = subprocess.run([CDAS_BIN, "config", "--config", CONFIG_8X8, "--set", "grid.colls=8"], capture_output=True, text=True)
    assert cli.returncode == 2
    assert str(e.value) in cli.stderr
    with pytest.raises(ValueError, match="nonexistent.yaml: config file not found"):
        cdas.load_config("/nonexistent.yaml")


def test_bad_input_raises_and_the_interpreter_survives(tmp_path):
    env = cdas.Env(CONFIG_8X8, seed=0)
    with pytest.raises(ValueError, match="reset"):
        env.step(0)
    obs, _ = env.reset()
    with pytest.raises(ValueError, match="out of range"):
        env.step(len(env.actions))
    with pytest.raises(ValueError, match="out of range"):
        env.step(-1)
    with pytest.raises(ValueError, match="integer"):
        env.step("north")
    with pytest.raises(ValueError, match="not a dict"):
        env.step({0: 1})
    with pytest.raises(ValueError):
        env.observe(5)
    with pytest.raises(ValueError, match="read-only"):
        obs.mean[0, 0] = 1.0
    while not env.done:
        env.step(0)
    with pytest.raises(ValueError, match="after the episode ended"):
        env.step(0)
    j3 = cdas.Env(CONFIG_J3, seed=0)
    obs, info = j3.reset()
    assert sorted(obs) == [0, 1, 2] and info["acting"] == [0, 1, 2]
    with pytest.raises(ValueError, match="agents 0, 1, 2"):
        j3.step({0: 1})
    obs, rewards, terms, truncs, infos = j3.step({0: 1, 1: 2, 2: 3})
    assert len(obs) == 1 and list(obs) == infos[0]["acting"] and set(rewards) == {0, 1, 2}
    # A damaged checkpoint is refused with the file named.
    damaged = tmp_path / "damaged.pt"
    good = open(os.path.join(ROOT, "checkpoints/8x8_sigma0.0625_return/checkpoint.pt"), "rb").read()
    damaged.write_bytes(good[: len(good) // 2])
    with pytest.raises(ValueError, match="damaged.pt"):
        cdas.make_policy("das", CONFIG_8X8, {"planner.return": str(damaged)})
    with pytest.raises(ValueError, match="unknown policy"):
        cdas.make_policy("nope", CONFIG_8X8)


class Raises:
    def decide(self, obs):
        if obs.step >= 2:
            raise KeyError("the policy's own bug")
        return 0


def test_an_exception_in_a_python_policy_stops_the_run_with_its_traceback_and_trial():
    cdas.register_policy("raises", Raises)
    with pytest.raises(RuntimeError) as e:
        cdas.evaluate(CONFIG_8X8, policies=["raises"], trials=3, threads=2, reference="")
    text = str(e.value)
    assert "Python policy 'raises' (trial " in text and "measurement 2" in text
    assert "KeyError" in text and "the policy's own bug" in text and "test_cdas.py" in text
    with pytest.raises(ValueError, match="built-in"):
        cdas.register_policy("eig", Raises)


def test_a_view_outlives_its_call_without_its_stream():
    kept = []

    class Keeps:
        def decide(self, obs):
            kept.append(obs)
            return 0

    cdas.register_policy("keeps", Keeps)
    cdas.evaluate(CONFIG_8X8, policies=["keeps"], trials=1, max_measurements=3, threads=1, reference="")
    assert kept[0].mean.shape == (8, 8)
    with pytest.raises(ValueError, match="only inside decide"):
        kept[0].rng.uniform()


def test_generated_episodes_read_back_as_numpy(tmp_path):
    import h5py
    out = tmp_path / "e.h5"
    seen = []
    s = cdas.generate(CONFIG_8X8, out=out, episodes=6, overrides={"data.steps": 10},
                      progress=lambda d, t: seen.append((d, t)))
    assert s["episodes"] == 6 and seen[-1] == (6, 6)
    e = cdas.read_episodes(str(out))
    assert e["mean"].shape == (6, 11, 8, 8) and e["action"].shape == (6, 10, 4) and e["reward"].shape == (6, 10)
    with h5py.File(out, "r") as f:
        np.testing.assert_array_equal(np.asarray(f["reward"]).reshape(6, 10), e["reward"])
    (tmp_path / "bad.h5").write_bytes(b"garbage")
    with pytest.raises(ValueError, match="bad.h5"):
        cdas.read_episodes(str(tmp_path / "bad.h5"))


def test_a_planners_last_plans_are_its_decision_and_other_policies_have_none():
    config = cdas.load_config(os.path.join(ROOT, "configs/eval/8x8_J3k4_sigma0.35_gain.yaml"),
                              {"planner.samples": 12, "rollout.samples": 16})
    env = cdas.Env(config, seed=1)
    obs, info = env.reset()
    das = cdas.make_policy("das", env.config)
    with pytest.raises(ValueError, match="has not decided yet"):
        das.last_plans()
    action = das.decide(obs[info["acting"][0]])
    plans = das.last_plans()
    assert plans["actions"].ndim == 2 and plans["actions"].shape[0] == 12
    assert plans["actions"][plans["best"], 0] == action
    assert ((plans["actions"] >= 0) & (plans["actions"] < len(env.actions))).all()
    assert plans["ranking"].startswith("rollout(16 draws")
    # The rollout ranker: each score is minus the plan's rollout value, the same for plans that share a first action.
    assert np.array_equal(plans["scores"], -plans["rollout_measurements"])
    first = plans["actions"][:, 0]
    for a in np.unique(first):
        assert np.unique(plans["rollout_measurements"][first == a]).size == 1
    assert plans["gains"] is None
    with pytest.raises(ValueError, match="keeps no plans"):
        cdas.make_policy("eig", env.config).last_plans()
