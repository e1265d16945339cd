#!/usr/bin/python3
"""vkinterp's Python classes against SciPy's, construction plus evaluation, in one run.

    PYTHONPATH=build/default/python /usr/bin/python3 bench/python_peer.py [--series N] [--points N]
        [--queries N] [--repeat R]

The workload of vkinterp_bench's natural_x_1d / pchip_x_1d:
10,000 series of 1,000 uneven points, each evaluated at 1,000 query points (10 M values), y
C-contiguous float32 with the points along the last axis (vkinterp reads it in place; SciPy
takes it as given and computes in float64). For each class it prints the best of R runs of SciPy,
of vkinterp on the CPU reference and on the device ("auto"), and the ratios; then the same for
a call of an object already built and called once ("later calls": SciPy's object evaluates what
it built, vkinterp's what it prepared at its first call), at the same queries and at 10.
"""

import argparse
import time

import numpy as np
import scipy.interpolate as si

import vkinterp


def best(f, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--series", type=int, default=10000)
    p.add_argument("--points", type=int, default=1000)
    p.add_argument("--queries", type=int, default=1000)
    p.add_argument("--repeat", type=int, default=3)
    a = p.parse_args()
    rng = np.random.default_rng(1)
    x = np.concatenate([[0.0], np.cumsum(rng.uniform(0.5, 1.5, a.points - 1))])
    y = rng.normal(size=(a.series, a.points)).cumsum(axis=1).astype(np.float32)
    xq = np.sort(rng.uniform(x[0], x[-1], a.queries))
    values = a.series * a.queries
    print(f"{a.series} series x {a.points} points, {a.queries} queries each ({values / 1e6:.0f} M values); "
          f"device: {vkinterp.device_name('auto')}")
    for name in ("CubicSpline", "PchipInterpolator"):
        ours, theirs = getattr(vkinterp, name), getattr(si, name)
        t_scipy = best(lambda: theirs(x, y, axis=-1)(xq), a.repeat)
        row = f"{name:<18} SciPy {values / t_scipy / 1e6:6.2f} M/s"
        for device in ("cpu", "auto"):
            ours(x, y[:2], axis=-1, device=device)(xq)  # the engine and its pipelines, once
            t = best(lambda: ours(x, y, axis=-1, device=device)(xq), a.repeat)
            row += f" | {device} {values / t / 1e6:6.2f} M/s ({t_scipy / t:.2f}x)"
        print(row)
        for q in (xq, xq[:: max(1, xq.size // 10)][:10]):
            built = theirs(x, y, axis=-1)
            t_scipy = best(lambda: built(q), a.repeat)
            row = f"  later calls at {q.size:>5} queries: SciPy {t_scipy * 1e3:7.2f} ms"
            for device in ("cpu", "auto"):
                s = ours(x, y, axis=-1, device=device)
                s(q)
                t = best(lambda: s(q), a.repeat)
                row += f" | {device} {t * 1e3:7.2f} ms ({t_scipy / t:.2f}x)"
            print(row)


if __name__ == "__main__":
    main()
