#!/usr/bin/env python3
"""The Python propagator's cost per state (docs/performance.md).

    PYTHONPATH=build/python /usr/bin/python3 python/bench_propagator.py [--samples 100000]
        [--cpp-bench build/bench/bench_generic_propagation] [--rounds 3] [--repeat 5] [--test1-only]

For each shipped model and order: the theory's generation, the Propagator's construction
(the mean state) and states() over an array of times, in microseconds per state; and, for
comparison, a Python loop calling state(t) once per time.

Then the two figures of issue #17 against the C++ that python/src/module.cpp runs
(bench/bench_generic_propagation.cpp): states() over test1's 3000 times in 30 orbital periods,
from the order-6 attitude theory with method="series", and Series.__call__ of that theory's
n_mu at 10^6 points. Each is the median and the minimum of --rounds rounds of --repeat runs, on
both sides (for C++, Google Benchmark repetitions); with --cpp-bench each round runs the
benchmark first, the two sides' numbers are compared, and the ratios Python/C++ printed.
"""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

# This directory holds the package's sources (python/deprit) without the extension: import
# the built package from PYTHONPATH instead.
sys.path = [p for p in sys.path if os.path.abspath(p or ".") != os.path.dirname(os.path.abspath(__file__))]
import deprit  # noqa: E402

# test1's parameters, osculating state and period, as the Section 4 example defines them.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "examples", "python"))
from section4 import test1  # noqa: E402

CASES = [
    ("duffing", 8, {"beta": 0.1}, {"theta": 0.3, "J": 0.05}),
    ("pendulum", 12, {}, {"theta": 1.0, "J": 0.08}),
    ("attitude", 4, {"n": 1e-3, "kappa": -1e-7, "a1": 0.15, "a3": 0.1},
     {"ell": 0.1, "mu": 0.2, "nu": 0.3, "L": 0.5, "M": 1.0, "N": 0.6}),
    ("attitude", 6, {"n": 1e-3, "kappa": -1e-7, "a1": 0.15, "a3": 0.1},
     {"ell": 0.1, "mu": 0.2, "nu": 0.3, "L": 0.5, "M": 1.0, "N": 0.6}),
]

# Issue #17's measurements; bench_generic_propagation.cpp has the same constants.
TEST1_ORDER = 6
TEST1_SAMPLES = 3000
TEST1_PERIODS = 30
SERIES = "n_mu"
POINTS = 1000000


def best(f, repeat=3):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def timings(f, repeat, clocks=None):
    """The real times of repeat runs of f, in seconds; their CPU times appended to clocks."""
    times = []
    for _ in range(repeat):
        c0, t0 = time.process_time(), time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
        if clocks is not None:
            clocks.append(time.process_time() - c0)
    return times


def series_values(params, state):
    """The points of bench_generic_propagation.cpp's Setup::column, with the same operations
    (k * step + start), so the same doubles; the parameters as scalars, broadcast as a user's
    call would have them."""
    k = np.arange(POINTS, dtype=np.float64)

    def sweep(start, stop):
        return k * ((stop - start) / (POINTS - 1)) + start

    cI, cJ = state["L"], state["N"]
    values = dict(params)
    values.update(M=sweep(0.9, 1.1), N=sweep(0.9 * cJ, 1.1 * cJ), L=sweep(0.9 * cI, 1.1 * cI),
                  cI=sweep(0.3, 0.4), sI=sweep(math.sqrt(1 - 0.3 * 0.3), math.sqrt(1 - 0.4 * 0.4)),
                  cJ=sweep(0.5, 0.9), sJ=sweep(math.sqrt(1 - 0.5 * 0.5), math.sqrt(1 - 0.9 * 0.9)))
    for angle in ("ell", "mu", "nu"):
        values[angle] = sweep(0.0, 2 * math.pi)
    return values


def run_cpp(path, repeat):
    """Per benchmark, the real and the CPU time per iteration of each repetition, in
    seconds; the binary's check lines; its load average."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "bench.json")
        output = subprocess.run([path, "--benchmark_repetitions=%d" % repeat, "--benchmark_out=" + out,
                                 "--benchmark_out_format=json"],
                                check=True, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        with open(out) as f:
            report = json.load(f)
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    runs = {}
    for b in report["benchmarks"]:
        if b.get("run_type") == "iteration":
            run = runs.setdefault(b["run_name"].split("/")[0], ([], []))
            run[0].append(b["real_time"] * scale[b["time_unit"]])
            run[1].append(b["cpu_time"] * scale[b["time_unit"]])
    checks = [line for line in output.stdout.splitlines() if line.startswith("check:")]
    return runs, checks, report["context"].get("load_avg")


def issue17(args):
    params, state, period = test1()
    t0 = time.perf_counter()
    theory = deprit.generate(deprit.models.attitude(), TEST1_ORDER, progress=False)
    generate = time.perf_counter() - t0
    p = deprit.Propagator(theory, params, state, method="series")
    # bench_propagation's and bench_generic_propagation's t_k = k * 30 P / 3000, k = 1 ... 3000.
    times = np.arange(1, TEST1_SAMPLES + 1) * float(TEST1_PERIODS) * period / TEST1_SAMPLES
    series = theory[SERIES]
    values = series_values(params, state)

    x = p.states(times)
    y = series(**values)
    total = 0.0
    for v in y.tolist():  # in order, as the C++ check sums
        total += v
    python_checks = ["check: state at t_%d: %s" % (TEST1_SAMPLES, " ".join("%.17g" % v for v in x[-1])),
                     "check: %s (%d terms) summed over the %d points: %.17g" % (SERIES, len(series), POINTS, total)]

    print("\ntest1, order %d (generated in %.3f s), method=\"series\": %d times over %d orbital periods; "
          "%s (%d terms) at %d points." % (TEST1_ORDER, generate, TEST1_SAMPLES, TEST1_PERIODS, SERIES, len(series),
                                           POINTS))
    # Rounds of the C++ benchmark then the Python runs, so that a burst of load on the shared
    # host falls on both sides rather than on one.
    cpp_runs, loads = {}, []
    py_runs = {"states": ([], []), "series": ([], [])}
    for _ in range(args.rounds):
        if args.cpp_bench:
            runs, cpp_checks, load = run_cpp(args.cpp_bench, args.repeat)
            for name, (real, cpu) in runs.items():
                run = cpp_runs.setdefault(name, ([], []))
                run[0].extend(real)
                run[1].extend(cpu)
            loads.append(load)
            if cpp_checks != python_checks:
                print("the C++ benchmark computed other numbers:")
                for line in cpp_checks:
                    print("  C++    " + line)
                for line in python_checks:
                    print("  Python " + line)
                sys.exit(1)
        py_runs["states"][0].extend(timings(lambda: p.states(times), args.repeat, py_runs["states"][1]))
        py_runs["series"][0].extend(timings(lambda: series(**values), args.repeat, py_runs["series"][1]))
    if args.cpp_bench:
        print("C++: %s; load average (1, 5, 15 min) at each round's start: %s" % (
            args.cpp_bench, "; ".join(" ".join("%.2f" % v for v in load or []) for load in loads)))
        print("the same numbers on both sides (the last state and the sum of the series' values, to 17 digits)")

    def summary(runs):  # real, then CPU: (median, minimum) each
        return [(statistics.median(v), min(v)) for v in runs]

    cpp = {name: summary(v) for name, v in cpp_runs.items()}
    python_states, python_series = summary(py_runs["states"]), summary(py_runs["series"])
    # A call's fixed cost, for where a ratio above 1 would come from: the secular state of
    # one time is a few multiplications in C++, the rest is the binding's (the arrays, the GIL).
    one_time = times[:1]
    one_point = {name: (float(v[0]) if isinstance(v, np.ndarray) else v) for name, v in values.items()}
    call_states = min(timings(lambda: [p.states(one_time, secular=True) for _ in range(1000)], args.repeat)) / 1000
    call_series = min(timings(lambda: [series(**one_point) for _ in range(1000)], args.repeat)) / 1000

    print("%d rounds of %d runs each (Google Benchmark repetitions for C++): median (minimum)"
          % (args.rounds, args.repeat))
    print("%-34s %20s %20s %16s" % ("", "C++", "Python", "Python/C++"))

    def pair(v, scale):
        return "%.2f (%.2f)" % (v[0] * scale, v[1] * scale)

    rows = [
        ("states(), per state (us)", 1e6 / TEST1_SAMPLES, "BM_generic_ephemeris_test1", python_states),
        ("%s, 10^6 points (ms)" % SERIES, 1e3, "BM_series_evaluate_1e6", python_series),
    ]
    for what, scale, name, py in rows:
        for clock, label in ((0, "real"), (1, "CPU")):
            c = cpp[name][clock] if name in cpp else None
            p_ = py[clock]
            ratio = "%.2f (%.2f)" % (p_[0] / c[0], p_[1] / c[1]) if c else "-"
            print("%-34s %20s %20s %16s" % (what + ", " + label, pair(c, scale) if c else "-", pair(p_, scale), ratio))
    for order in (4, 8):
        c = cpp.get("BM_compiled%d_ephemeris_test1" % order)
        if c:
            print("%-34s %20s   AttitudePropagator, Newton, the emitted order-%d module"
                  % ("C++ compiled order %d, real (us)" % order, "%.3f (%.3f)" % (c[0][0] * 1e6 / TEST1_SAMPLES,
                                                                              c[0][1] * 1e6 / TEST1_SAMPLES), order))
    print("one call (minimum): states(one time, secular=True) %.2f us; %s at one point (scalars) %.2f us"
          % (1e6 * call_states, SERIES, 1e6 * call_series))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=100000)
    parser.add_argument("--cpp-bench", help="bench_generic_propagation, run for the C++ figures")
    parser.add_argument("--repeat", type=int, default=5, help="runs of each issue #17 measurement per round")
    parser.add_argument("--rounds", type=int, default=1, help="rounds of C++ then Python runs (issue #17)")
    parser.add_argument("--test1-only", action="store_true", help="only the issue #17 measurements")
    args = parser.parse_args()
    if not args.test1_only:
        models(args)
    issue17(args)


def models(args):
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
