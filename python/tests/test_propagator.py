# The propagator against deprit propagate --model (the CSV of the just-built CLI).
import io
import subprocess

import numpy as np
import pytest

import deprit


def cli_states(cli, model, order, params, state, t_end, steps):
    args = [cli, "--quiet", "propagate", "--model", str(model), "--order", str(order),
            "--state", ",".join("%s=%.17g" % kv for kv in state.items()),
            "--t-end", repr(t_end), "--steps", str(steps)]
    if params:
        args += ["--params", ",".join("%s=%.17g" % kv for kv in params.items())]
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    header = out.splitlines()[0].split(",")
    return header, np.loadtxt(io.StringIO(out), delimiter=",", skiprows=1, ndmin=2)


CASES = [
    ("duffing", 4, {"beta": 0.1}, {"theta": 0.3, "J": 0.05}, 10.0),
    ("pendulum", 6, {}, {"theta": 1.0, "J": 0.08}, 20.0),
    ("attitude", 4, {"n": 1e-3, "kappa": -1e-7, "a1": 0.15, "a3": 0.1},
     {"ell": 0.1, "mu": 0.2, "nu": 0.3, "L": 0.5, "M": 1.0, "N": 0.6}, 100.0),
]


@pytest.mark.parametrize("name,order,params,state,t_end", CASES, ids=[c[0] for c in CASES])
def test_states_equal_the_cli(cli, source_dir, name, order, params, state, t_end):
    model = source_dir / "models" / (name + ".toml")
    header, table = cli_states(cli, model, order, params, state, t_end, 20)
    theory = deprit.generate(deprit.load_model(model), order, progress=False)
    p = deprit.Propagator(theory, params, state)
    assert ["t"] + p.columns == header
    x = p.states(table[:, 0])
    assert x.shape == (21, len(p.columns))
    np.testing.assert_allclose(x, table[:, 1:], rtol=1e-13, atol=1e-15)
    assert p.mean.shape == (len(p.columns),)
    assert p.frequencies.shape == (len(p.columns) // 2,)
    np.testing.assert_allclose(p.state(table[3, 0]), table[3, 1:], rtol=1e-13, atol=1e-15)


def test_shapes_and_secular(duffing4):
    p = deprit.Propagator(duffing4, {"beta": 0.1}, {"theta": 0.3, "J": 0.05})
    assert p.columns == ["theta", "J"]
    assert p.states(np.zeros((2, 3))).shape == (2, 3, 2)
    assert p.states(np.array(1.0)).shape == (2,)
    np.testing.assert_allclose(p.states([0.0])[0], [0.3, 0.05], rtol=1e-12)
    m = p.states(np.array([0.0, 2.0]), secular=True)
    np.testing.assert_allclose(m[1, 0], p.mean[0] + 2.0 * p.frequencies[0], rtol=1e-14)
    assert m[1, 1] == p.mean[1]


def test_bad_input(duffing4):
    with pytest.raises(ValueError, match="no value for 'J'"):
        deprit.Propagator(duffing4, {"beta": 0.1}, {"theta": 0.3})
    with pytest.raises(ValueError, match="'x' is not a coordinate"):
        deprit.Propagator(duffing4, {"beta": 0.1}, {"theta": 0.3, "J": 0.1, "x": 1})
    with pytest.raises(ValueError, match="beta"):
        deprit.Propagator(duffing4, {}, {"theta": 0.3, "J": 0.1})
    with pytest.raises(ValueError):
        deprit.Propagator(duffing4, {"beta": 0.1}, {"theta": float("nan"), "J": 0.1})
    no_transforms = deprit.generate(deprit.models.duffing(), 2, transforms=False, progress=False)
    with pytest.raises(ValueError):
        deprit.Propagator(no_transforms, {"beta": 0.1}, {"theta": 0.3, "J": 0.1})
    p = deprit.Propagator(duffing4, {"beta": 0.1}, {"theta": 0.3, "J": 0.05})
    with pytest.raises(ValueError):
        p.states([float("inf")])
