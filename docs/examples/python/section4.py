#!/usr/bin/env python3
"""The paper's Section 4 test1 from Python (docs/python.md).

Generates the order-6 theory of the attitude model with deprit.generate, propagates the
osculating state of test1 over 30 orbital periods with deprit.Propagator, takes the reference
numerical integration from `deprit compare` (its numerical.csv), and plots the errors of the
theory (mu, nu, M and L) with matplotlib into a PNG. The errors are also checked against the
ones `deprit compare` computes itself (errors_full.csv).

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/python/section4.py \\
        --deprit build/deprit --out /tmp/section4
"""

import argparse
import math
import os
import subprocess
import sys

import numpy as np

import deprit


def test1(gm=398600.4415):
    """test1's parameters (n, kappa, a1, a3), osculating state and orbital period, in the
    units of src/model/cases.cpp: seconds, radians, M in units of its initial value."""
    A, C, a = 400.0, 600.0, 13000.0            # kg km^2, kg km^2, km
    M0 = C * (2 * math.pi / 60)                # 1 rotation per minute about the axis
    n = math.sqrt(gm / (a * a * a))
    params = {"n": n, "kappa": -gm * (C - A) / (2 * a * a * a) / M0, "a1": M0 / A, "a3": M0 / C}
    state = {"ell": 1.0, "mu": 0.0, "nu": 0.0, "L": math.cos(70 * math.pi / 180), "M": 1.0,
             "N": math.cos(1e-3)}
    return params, state, 2 * math.pi / n


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--deprit", default=os.environ.get("DEPRIT_CLI", "build/deprit"),
                        help="the deprit executable (for its reference integration)")
    parser.add_argument("--order", type=int, default=6)
    parser.add_argument("--periods", type=float, default=30)
    parser.add_argument("--samples", type=int, default=3000)
    parser.add_argument("--out", default="section4", help="output directory")
    parser.add_argument("--tolerance", type=float, default=1e-3,
                        help="the largest difference from deprit compare's errors, relative to them")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)

    params, state, period = test1()
    theory = deprit.generate(deprit.models.attitude(), args.order, progress=False)
    # The mean state by Newton's method, in the model's chart (its [chart]: the inclinations).
    propagator = deprit.Propagator(theory, params, state)

    reference_dir = os.path.join(args.out, "compare")
    subprocess.run([args.deprit, "--quiet", "compare", "--case", "test1", "--order", str(args.order),
                    "--periods", repr(args.periods), "--samples", str(args.samples),
                    "--out", reference_dir], check=True, stdout=subprocess.DEVNULL)
    reference = np.loadtxt(os.path.join(reference_dir, "numerical.csv"), delimiter=",", skiprows=1)
    columns = ["t"] + propagator.columns
    t = reference[:, 0]
    exact = dict(zip(columns, reference.T))
    for name, value in state.items():
        if not math.isclose(exact[name][0], value, rel_tol=1e-15, abs_tol=1e-15):
            sys.exit("section4: the reference starts at %s = %r, not %r" % (name, exact[name][0], value))

    x = propagator.states(t)                   # one row per time: ell, mu, nu, L, M, N
    ours = dict(zip(propagator.columns, x.T))
    errors = {
        "mu (rad)": ours["mu"] - exact["mu"],
        "nu (rad)": ours["nu"] - exact["nu"],
        "M (relative)": (ours["M"] - exact["M"]) / exact["M"],
        "L (relative)": (ours["L"] - exact["L"]) / exact["L"],
    }

    # How far the propagated start is from the given state (Newton's residual, at rounding):
    # the Python propagation may differ from deprit compare's by that much more.
    start = dict(zip(propagator.columns, propagator.state(0.0)))
    residual = {"mu (rad)": abs(start["mu"] - state["mu"]), "nu (rad)": abs(start["nu"] - state["nu"]),
                "M (relative)": abs(start["M"] - state["M"]) / state["M"],
                "L (relative)": abs(start["L"] - state["L"]) / state["L"]}
    # deprit compare's own errors of the full theory: the same theory, propagated in C++.
    cli = np.loadtxt(os.path.join(reference_dir, "errors_full.csv"), delimiter=",", skiprows=1)
    cli_errors = dict(zip(["t", "mu (rad)", "nu (rad)", "lambda", "M (relative)", "L (relative)"], cli.T))
    for name, e in errors.items():
        scale = np.max(np.abs(cli_errors[name]))
        gap = np.max(np.abs(e - cli_errors[name]))
        allowed = args.tolerance * scale + 2 * residual[name] + 1e-15
        print("%-13s max |error| %.3e (deprit compare: %.3e), largest difference %.1e (allowed %.1e)"
              % (name, np.max(np.abs(e)), scale, gap, allowed))
        if gap > allowed:
            sys.exit("section4: the Python propagation of %s differs from deprit compare's by %.1e" % (name, gap))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(len(errors), 1, sharex=True, figsize=(8, 9))
    for ax, (name, e) in zip(axes, errors.items()):
        ax.plot(t / period, e, linewidth=0.7)
        ax.set_ylabel(name)
        ax.grid(True, linewidth=0.3)
    axes[0].set_title("test1, order-%d theory minus numerical integration" % args.order)
    axes[-1].set_xlabel("orbital periods")
    fig.tight_layout()
    png = os.path.join(args.out, "errors.png")
    fig.savefig(png, dpi=100)
    print("section4: wrote", png)


if __name__ == "__main__":
    main()
