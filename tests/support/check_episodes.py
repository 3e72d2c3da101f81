#!/usr/bin/python3
"""Reads a `cdas generate` file with h5py alone and checks its layout and a few values.
Usage: check_episodes.py FILE EPISODES STEPS ROWS COLS"""
import sys

import h5py
import numpy as np

path, E, T, R, C = sys.argv[1], *map(int, sys.argv[2:6])
n = R * C
f = h5py.File(path, "r")
assert f.attrs["schema"] in (b"cdas.episodes", "cdas.episodes"), f.attrs["schema"]
assert f.attrs["schema_version"] == 1
Q = int(f.attrs["max_cells"])
shapes = {"action": (E, T, 4), "agent": (E, T), "cells": (E, T, Q), "obs": (E, T, Q), "mean": (E, T + 1, n),
          "var": (E, T + 1, n), "position": (E, T + 1), "travel_s": (E, T), "sensing_s": (E, T),
          "time_s": (E, T), "reward": (E, T), "recovered": (E, T + 1), "targets": (E, 1)}
for name, shape in shapes.items():
    assert f[name].shape == shape, (name, f[name].shape, shape)
    assert f[name].compression == "gzip", name
table, action_cells, action = f["action_table"][:], f["action_cells"][:], f["action"][:]
assert table.shape[1] == 3 and action_cells.shape == (table.shape[0], Q)
# Each step's row/col/dir is the action table's row for its id, and its cells are that action's.
assert np.array_equal(table[action[..., 3]], action[..., :3])
assert np.array_equal(action_cells[action[..., 3]], f["cells"][:])
sigma = float(f.attrs["sigma"])
assert np.allclose(f["mean"][:, 0, :], 1.0 / n) and np.allclose(f["var"][:, 0, :], sigma ** 2)
assert np.all(f["var"][:, 1:, :] <= f["var"][:, :-1, :] + 1e-9), "variance never grows"
r = f["reward"][:]
assert np.all(r >= -1) and np.all(r <= 1)
assert np.all(f["recovered"][:, 0] == 0)
# The mean after the last step agrees with the Kalman closed form from the stored observations.
e = 0
looks, sums = np.zeros(n), np.zeros(n)
for t in range(T):
    for cell, y in zip(f["cells"][e, t], f["obs"][e, t]):
        if cell >= 0:
            looks[cell] += 1
            sums[cell] += y
assert np.allclose(f["mean"][e, T], (1.0 / n + sums) / (looks + 1), atol=1e-5)
print("ok", path, dict(f.attrs["grid_rows"] and {"episodes": E, "steps": T}))
