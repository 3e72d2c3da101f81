"""cdas from Python: configs, a steppable search, every registered policy, policies written in
Python that the C++ evaluator runs, and the evaluate and generate jobs (docs/python.md).

    import cdas
    config = cdas.load_config("configs/eval/8x8_sigma0.0625.yaml")
    env = cdas.Env(config, seed=0)
    obs, info = env.reset()
    eig = cdas.make_policy("eig", config)
    while not env.done:
        obs, reward, terminated, truncated, info = env.step(eig.decide(obs))
"""

from __future__ import annotations

import json
import os
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Union

from . import _core
from ._core import Actions, Config, Observation, Policy, Rng, read_episodes

__all__ = [
    "Actions", "Config", "Env", "Observation", "Policy", "Rng", "evaluate", "generate", "load_config",
    "make_policy", "parse_config", "policy_names", "read_episodes", "register_policy",
]

Overrides = Union[None, Mapping[str, Any], Iterable[str]]


def _override_args(overrides: Overrides) -> List[str]:
    """{"eval.trials": 10} or ["eval.trials=10"] as the CLI's --set arguments (values as YAML)."""
    if overrides is None:
        return []
    if isinstance(overrides, Mapping):
        return [f"{key}={json.dumps(value)}" for key, value in overrides.items()]
    if isinstance(overrides, str):
        raise TypeError("overrides: a dict {key: value} or a list of 'key=value' strings, not one string")
    return [str(o) for o in overrides]


def load_config(path: Union[str, os.PathLike, None] = None, overrides: Overrides = None) -> Config:
    """The resolved config of a YAML file (None: the defaults) with overrides applied, as
    `cdas --config PATH --set key=value` reads it. A bad key or value raises ValueError with the
    message the command line prints."""
    return _core._load_config("" if path is None else os.fspath(path), _override_args(overrides))


def parse_config(yaml_text: str, overrides: Overrides = None, source: str = "<string>") -> Config:
    """A config from YAML text."""
    return _core._parse_config(yaml_text, source, _override_args(overrides))


def _config_to_dict(self: Config) -> Dict[str, Any]:
    return json.loads(self.to_json())


def _config_with(self: Config, overrides: Overrides) -> Config:
    return _core._parse_config(self.to_yaml(), self.source, _override_args(overrides))


Config.to_dict = _config_to_dict
Config.with_overrides = _config_with
Config.__getitem__ = lambda self, key: _config_to_dict(self)[key]


def _as_config(config: Union[Config, str, os.PathLike, None], overrides: Overrides = None) -> Config:
    if isinstance(config, Config):
        return config.with_overrides(overrides) if overrides else config
    return load_config(config, overrides)


class Env:
    """One search of the team simulator, stepped from Python in the Gymnasium style.

    Episode n of an Env with seed s is trial n of `cdas evaluate` with seed s: the same targets,
    start cells and random streams, so the same actions give the same measurements. The episode
    ends (terminated) at the team's first full recovery, or (truncated) after
    eval.max_measurements team measurements.

    One agent: step(action) -> (obs, reward, terminated, truncated, info).
    Several agents (PettingZoo's parallel API, on the simulator's asynchronous clock): obs is a dict
    {agent: Observation} of the agents that act next (all of them at reset, then whichever agent is
    free first), step takes {agent: action} for exactly those, and rewards, terminations,
    truncations and infos are dicts over every agent. info["acting"] lists the agents that act next.
    The reward is -1 per team measurement.
    """

    def __init__(self, config: Union[Config, str, os.PathLike, None] = None, seed: Optional[int] = None,
                 overrides: Overrides = None):
        self.config = _as_config(config, overrides)
        self._seed = int(self.config["seed"] if seed is None else seed)
        self._env = _core._Env(self.config, self._seed)
        self._next_trial = 0

    def reset(self, seed: Optional[int] = None, options: Optional[Mapping[str, Any]] = None):
        """Starts the next trial (options={"trial": n} for trial n); a new seed starts again at trial 0."""
        if seed is not None:
            self._seed = int(seed)
            self._next_trial = 0
        trial = int(options["trial"]) if options and "trial" in options else self._next_trial
        self._next_trial = trial + 1
        return self._env.reset(self._seed, trial)

    def step(self, actions):
        return self._env.step(actions)

    def observe(self, agent: int = 0) -> Observation:
        """Agent `agent`'s current view."""
        return self._env.observation(agent)

    def unwrapped_truth(self) -> Dict[str, Any]:
        """The hidden truth of the episode: the target cells, the start cells and the {0,1} grid."""
        return self._env.unwrapped_truth()

    def result(self) -> Dict[str, Any]:
        """The recovery curve and team cost so far, and the first recovery (None until it happens)."""
        return self._env.result()

    @property
    def actions(self) -> Actions:
        return self._env.actions

    @property
    def num_agents(self) -> int:
        return self._env.agents

    @property
    def possible_agents(self) -> List[int]:
        return list(range(self._env.agents))

    @property
    def agents(self) -> List[int]:
        """The agents that act next (empty once the episode is over)."""
        return self._env.acting_agents()

    @property
    def trial(self) -> int:
        return self._env.trial

    @property
    def seed(self) -> int:
        return self._env.seed

    @property
    def done(self) -> bool:
        return self._env.done


def policy_names() -> Dict[str, str]:
    """Every registered policy, built-in and registered from Python, with its summary."""
    return dict(_core._policy_names())


def make_policy(name: str, config: Union[Config, str, os.PathLike, None] = None, overrides: Overrides = None) -> Policy:
    """The policy `name` for one agent, made from the config as `cdas evaluate` makes it (das and cdas
    load the checkpoints that planner.* names). decide(obs) returns its action id."""
    return Policy(name, _as_config(config, overrides))


def register_policy(name: str, factory: Callable[[], Any], summary: str = "") -> None:
    """Makes `name` a policy that evaluate and generate accept. factory() returns an object with
    decide(obs) -> action id; one object is made per agent and trial. decide runs with the GIL, on
    the evaluator's worker threads; an exception in it stops the run with its traceback and the
    trial. Registering a name again replaces an earlier Python policy of that name."""
    _core._register_policy(name, factory, summary)


ProgressCallback = Optional[Callable[[int, int], None]]


def evaluate(config: Union[Config, str, os.PathLike, None] = None, policies: Optional[Iterable[str]] = None,
             trials: Optional[int] = None, seed: Optional[int] = None, max_measurements: Optional[int] = None,
             reference: Optional[str] = None, threads: Optional[int] = None, overrides: Overrides = None,
             progress: ProgressCallback = None) -> Dict[str, Any]:
    """`cdas evaluate` without files: the same trials for every policy, in parallel. Returns the
    content of results.json (per policy: censored measurements and cost, paired differences against
    the reference, and every trial's record). progress(done, total) is called after each trial."""
    o: Dict[str, Any] = dict(overrides or {})
    if policies is not None:
        o["eval.policies"] = list(policies)
    if trials is not None:
        o["eval.trials"] = int(trials)
    if seed is not None:
        o["seed"] = int(seed)
    if max_measurements is not None:
        o["eval.max_measurements"] = int(max_measurements)
    if reference is not None:
        o["eval.reference"] = reference
    if threads is not None:
        o["threads"] = int(threads)
    return json.loads(_core._evaluate(_as_config(config, o), progress))


def generate(config: Union[Config, str, os.PathLike, None] = None, out: Union[str, os.PathLike, None] = None,
             episodes: Optional[int] = None, policy: Optional[str] = None, seed: Optional[int] = None,
             overwrite: bool = False, overrides: Overrides = None, progress: ProgressCallback = None) -> Dict[str, Any]:
    """`cdas generate`: episodes of the data policy (EIG by default, or a Python policy) with reward
    labels, into an HDF5 file (out, or data.out) that read_episodes reads. Returns its summary."""
    o: Dict[str, Any] = dict(overrides or {})
    if episodes is not None:
        o["data.episodes"] = int(episodes)
    if policy is not None:
        o["data.policy"] = policy
    if seed is not None:
        o["seed"] = int(seed)
    return _core._generate(_as_config(config, o), "" if out is None else os.fspath(out), overwrite, progress)
