#!/usr/bin/env python3
"""The Python propagator's cost per state (docs/performance.md).

    PYTHONPATH=build/python /usr/bin/python3 python/bench_propagator.py [--samples 100000]

For each shipped model and order: the theory's generation, the Propagator's construction
(the mean state) and states() over an array of times, in microseconds per state; and, for
comparison, a Python loop calling state(t) once per time.
"""

import argparse
import os
import sys
import time

import numpy as np

# This directory holds the package's sources (python/deprit) without the extension: import
# the built package from PYTHONPATH instead.
sys.path = [p for p in sys.path if os.path.abspath(p or ".") != os.path.dirname(os.path.abspath(__file__))]
import deprit  # noqa: E402

CASES = [
    ("duffing", 8, {"beta": 0.1}, {"theta": 0.3, "J": 0.05}),
    ("pendulum", 12, {}, {"theta": 1.0, "J": 0.08}),
    ("attitude", 4, {"n": 1e-3, "kappa": -1e-7, "a1": 0.15, "a3": 0.1},
     {"ell": 0.1, "mu": 0.2, "nu": 0.3, "L": 0.5, "M": 1.0, "N": 0.6}),
    ("attitude", 6, {"n": 1e-3, "kappa": -1e-7, "a1": 0.15, "a3": 0.1},
     {"ell": 0.1, "mu": 0.2, "nu": 0.3, "L": 0.5, "M": 1.0, "N": 0.6}),
]


def best(f, repeat=3):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=100000)
    args = parser.parse_args()
    times = np.linspace(0.0, 1000.0, args.samples)
    loop = times[::20]
    print("%-9s %5s %12s %14s %16s %18s" % ("model", "order", "generate s", "Propagator ms",
                                            "states() us/state", "Python loop us/state"))
    for name, order, params, state in CASES:
        t0 = time.perf_counter()
        theory = deprit.generate(deprit.models.load(name), order, progress=False)
        generate = time.perf_counter() - t0
        t0 = time.perf_counter()
        p = deprit.Propagator(theory, params, state)
        construct = time.perf_counter() - t0
        vectorised = best(lambda: p.states(times)) / len(times)
        looped = best(lambda: [p.state(t) for t in loop]) / len(loop)
        print("%-9s %5d %12.3f %14.2f %16.2f %18.2f" % (name, order, generate, 1e3 * construct,
                                                       1e6 * vectorised, 1e6 * looped))


if __name__ == "__main__":
    main()
