"""Reads an exported bundle with numpy alone (no safetensors package) and checks it against what
the C++ side wrote: tensor names, shapes, sums and first values; the action table's masks against
its CSR lists; the reference output's shape. Usage: check_bundle.py BUNDLE EXPECTED.json"""
import json
import struct
import sys

import numpy as np

DTYPES = {"F32": np.float32, "F64": np.float64, "I32": np.int32, "I64": np.int64}


def read(path):
    with open(path, "rb") as f:
        raw = f.read()
    (n,) = struct.unpack("<Q", raw[:8])
    header = json.loads(raw[8:8 + n])
    data = raw[8 + n:]
    meta = header.pop("__metadata__", {})
    out = {}
    for name, h in header.items():
        b, e = h["data_offsets"]
        out[name] = np.frombuffer(data[b:e], dtype=DTYPES[h["dtype"]]).reshape(h["shape"])
    return out, meta


def main(bundle, expected_path):
    expected = json.load(open(expected_path))
    spec = json.load(open(f"{bundle}/model.json"))
    assert spec["format"] == "cdas.bundle/1", spec["format"]
    for file, tensors in expected.items():
        got, meta = read(f"{bundle}/{file}")
        assert meta["format"] == "cdas.bundle/1"
        assert sorted(got) == sorted(tensors), (file, sorted(set(got) ^ set(tensors)))
        for name, e in tensors.items():
            a = got[name]
            assert list(a.shape) == e["shape"], (file, name, a.shape, e["shape"])
            flat = a.astype(np.float64).ravel()
            assert np.allclose(flat[:len(e["head"])], e["head"], rtol=1e-6, atol=1e-7), (file, name)
            assert abs(flat.sum() - e["sum"]) <= 1e-5 * max(1.0, abs(e["sum"])), (file, name, flat.sum(), e["sum"])
    tables, _ = read(f"{bundle}/tables.safetensors")
    s = spec["spec"]
    n = s["rows"] * s["cols"]
    mask, off, cells = tables["actions.mask"], tables["actions.offsets"], tables["actions.cells"]
    assert mask.shape == (len(off) - 1, n)
    for a in range(mask.shape[0]):
        assert set(np.nonzero(mask[a])[0]) == set(cells[off[a]:off[a + 1]]), a
    abar = tables["schedule.alphas_cumprod"]
    assert abar.shape == (s["diffusion_steps"],) and np.all(np.diff(abar) < 0)
    ref, _ = read(f"{bundle}/reference.safetensors")
    assert ref["output"].shape == (ref["state"].shape[0],)
    print(f"bundle {bundle}: {sum(len(t) for t in expected.values())} tensors match, "
          f"{mask.shape[0]} actions, {len(abar)} schedule steps")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
