#!/usr/bin/python3
"""The command line end to end: `vkinterp eval` of 2 M segments on the CPU reference and on the
default Vulkan device, Vulkan's start-up included, as a user runs it.

The job: 20,000 uniform Catmull-Rom curves of 101 3-D points (a (20000, 101, 3) float32 .npy),
S = 8, to a dense .npy of (20000, 801, 3) float32 (192 MB). Each back end runs --runs times,
taking turns; the ratio is of the medians of the wall times. Start-up is measured apart: a job of
two curves with no pipeline cache (instance, device, pipelines and the timing of the output
paths) and with a warm one.

    /usr/bin/python3 bench/cli_eval_2m.py build/default/vkinterp [--out-dir DIR] [--family centripetal]

--out-dir decides where the output goes: a disk (the default, a temporary folder beside the
job) makes the file's writing and fsync part of every run; /dev/shm takes the disk out.
"""

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np


def run(cmd):
    start = time.perf_counter()
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({done.returncode}):\n{done.stderr}")
    m = re.search(r" in ([0-9.]+) s(?: \(kernels ([0-9.]+) s\))?", done.stderr)
    evaluation = float(m.group(1)) if m else float("nan")
    kernels = float(m.group(2)) if m and m.group(2) else float("nan")
    return wall, evaluation, kernels


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("vkinterp", help="the command-line tool (build/default/vkinterp)")
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--out-dir", help="where the outputs go (default: beside the job)")
    parser.add_argument("--family", default="uniform", choices=["uniform", "centripetal"])
    args = parser.parse_args()

    with tempfile.TemporaryDirectory(prefix="vkinterp-cli-eval-", dir=".") as work:
        rng = np.random.default_rng(2)
        points = np.cumsum(rng.normal(size=(20000, 101, 3)), axis=1).astype(np.float32)
        np.save(os.path.join(work, "points.npy"), points)
        curve = {"type": "cardinal", "points_npy": "points.npy", "samples_per_segment": 8}
        if args.family == "centripetal":
            curve["parameterization"] = "centripetal"
        job = os.path.join(work, "job.json")
        with open(job, "w") as f:
            json.dump({"curves": [curve]}, f)
        np.save(os.path.join(work, "small.npy"), points[:2, :5])
        small = os.path.join(work, "small.json")
        with open(small, "w") as f:
            json.dump({"curves": [dict(curve, points_npy="small.npy")]}, f)
        out = os.path.join(args.out_dir or work, f"vkinterp-cli-eval-{os.getpid()}.npy")
        cache = os.path.join(work, "pipeline-cache.bin")

        try:
            cold = [run([args.vkinterp, "--device", "gpu", "--pipeline-cache", "none", "eval", "--job", small,
                         "--out", out, "--dense"])[0] for _ in range(args.runs)]
            run([args.vkinterp, "--device", "gpu", "--pipeline-cache", cache, "eval", "--job", small, "--out", out,
                 "--dense"])
            warm = [run([args.vkinterp, "--device", "gpu", "--pipeline-cache", cache, "eval", "--job", small,
                         "--out", out, "--dense"])[0] for _ in range(args.runs)]
            cpu_small = [run([args.vkinterp, "--device", "cpu", "eval", "--job", small, "--out", out,
                              "--dense"])[0] for _ in range(args.runs)]
            results = {"cpu": [], "gpu": []}
            for _ in range(args.runs):
                for device in ("cpu", "gpu"):
                    results[device].append(run([args.vkinterp, "--device", device, "--pipeline-cache", cache,
                                                "eval", "--job", job, "--out", out, "--dense"]))
        finally:
            if os.path.exists(out):
                os.remove(out)

    print(f"start-up (a 2-curve job): gpu without a pipeline cache {statistics.median(cold):.3f} s, "
          f"with one {statistics.median(warm):.3f} s; cpu reference {statistics.median(cpu_small):.3f} s")
    print(f"2 M segments ({args.family}), 16,020,000 rows to a dense .npy of 192 MB in "
          f"{args.out_dir or 'a folder beside the job'}, {args.runs} runs each, taking turns:")
    for device, rows in results.items():
        walls = ", ".join(f"{w:.3f}" for w, _, _ in rows)
        print(f"  {device}: wall {statistics.median(w for w, _, _ in rows):.3f} s ({walls}); evaluation "
              f"{statistics.median(e for _, e, _ in rows):.3f} s"
              + (f", kernels {statistics.median(k for _, _, k in rows):.3f} s" if device == "gpu" else ""))
    ratio = statistics.median(w for w, _, _ in results["cpu"]) / statistics.median(w for w, _, _ in results["gpu"])
    print(f"  gpu / cpu reference, wall: {ratio:.2f}x")


if __name__ == "__main__":
    main()
