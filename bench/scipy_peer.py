#!/usr/bin/python3
"""SciPy, the peer of the series workloads, against vkinterp_bench's natural_x_1d and pchip_x_1d.

The same shapes as the benchmark program's workloads: 10,000 series of 1,000 values at one array
of uneven abscissae (steps drawn in [0.5, 1.5)), each evaluated at the same 1,000 uneven query
points, sorted. SciPy is timed building CubicSpline(x, y, axis=1, bc_type="natural") and
PchipInterpolator(x, y, axis=1) and calling them at the queries (construction plus evaluation,
as each vkinterp pass is; y in float64, SciPy's own precision). Then the benchmark program runs
those two workloads in the same invocation of this script, and the ratios are printed:

    /usr/bin/python3 bench/scipy_peer.py build/release/bench/vkinterp_bench

Each SciPy figure is the median of --repeats calls. Needs numpy and SciPy (Debian's
python3-numpy and python3-scipy, which cmake/setup.sh installs).
"""

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy
from scipy.interpolate import CubicSpline, PchipInterpolator

CURVES, POINTS, QUERIES = 10_000, 1_000, 1_000


def series(seed=11):
    rng = np.random.default_rng(seed)
    x = np.concatenate(([0.0], np.cumsum(rng.uniform(0.5, 1.5, POINTS - 1))))
    queries = np.sort(rng.uniform(0.0, x[-1], QUERIES))
    y = rng.uniform(-10.0, 10.0, (CURVES, POINTS))
    return x, y, queries


def scipy_rate(make, x, y, queries, repeats):
    """Rows (query values) per second of make(x, y)(queries), the median of `repeats` calls."""
    seconds = []
    for _ in range(repeats):
        start = time.perf_counter()
        out = make(x, y)(queries)
        seconds.append(time.perf_counter() - start)
        assert out.shape == (CURVES, QUERIES)
    return CURVES * QUERIES / statistics.median(seconds), statistics.median(seconds)


def bench_rates(bench, extra):
    """items_per_second of every natural_x_1d and pchip_x_1d back end in one benchmark run."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "runs.json")
        command = [bench, "--benchmark_filter=^(natural_x_1d|pchip_x_1d)/", f"--benchmark_out={out}",
                   "--benchmark_out_format=json"] + extra
        subprocess.run(command, check=True, stdout=sys.stderr)
        with open(out) as f:
            report = json.load(f)
    rates = {}
    for run in report["benchmarks"]:
        if run.get("run_type", "iteration") != "iteration" or "error_occurred" in run:
            continue
        workload, backend = run["name"].split("/")[:2]
        rates[(workload, backend)] = run["items_per_second"]
    return rates, report.get("context", {})


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bench", help="the vkinterp_bench program")
    parser.add_argument("--repeats", type=int, default=3, help="SciPy calls per figure (the median is kept)")
    parser.add_argument("bench_args", nargs="*", help="more options for vkinterp_bench (after --)")
    args = parser.parse_args()

    x, y, queries = series()
    peers = {
        "natural_x_1d": lambda x, y: CubicSpline(x, y, axis=1, bc_type="natural"),
        "pchip_x_1d": lambda x, y: PchipInterpolator(x, y, axis=1),
    }
    scipy_rates = {}
    for workload, make in peers.items():
        make(x, y[:10])(queries)  # warm
        rate, seconds = scipy_rate(make, x, y, queries, args.repeats)
        scipy_rates[workload] = rate
        print(f"scipy {workload}: {seconds:.3f} s a call, {rate / 1e6:.1f} M rows/s", file=sys.stderr)

    rates, context = bench_rates(args.bench, args.bench_args)
    print(f"{CURVES} series x {POINTS} uneven points, {QUERIES} queries each; construction plus evaluation")
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores; "
          f"SciPy {scipy.__version__}, numpy {np.__version__} (one thread)")
    if "device" in context:
        print(f"device: {context['device']}")
    print(f"{'workload':<14} {'back end':<21} {'M rows/s':>9} {'/ SciPy':>8}")
    for workload, peer in scipy_rates.items():
        print(f"{workload:<14} {'scipy':<21} {peer / 1e6:9.1f} {1.0:7.2f}x")
        for (w, backend), rate in sorted(rates.items()):
            if w == workload:
                print(f"{workload:<14} {backend:<21} {rate / 1e6:9.1f} {rate / peer:7.2f}x")
    missing = [w for w in scipy_rates if not any(k[0] == w for k in rates)]
    if missing:
        sys.exit(f"vkinterp_bench ran none of {', '.join(missing)}")


if __name__ == "__main__":
    main()
