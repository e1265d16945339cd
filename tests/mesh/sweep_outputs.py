#!/usr/bin/python3
"""vkinterp frames and vkinterp sweep, checked by independent references and readers.

    /usr/bin/python3 tests/mesh/sweep_outputs.py build/default/vkinterp [--device cpu|auto]

1. Frenet frames, curvature and torsion of a hermite curve against numpy: each segment's cubic
   evaluated in float64 from the job's points and tangents, T = r'/|r'|, B = r' x r'' / |r' x r''|,
   curvature |r' x r''| / |r'|^3, torsion (r' x r'') . r''' / |r' x r''|^2.
2. Rotation-minimizing frames against the frame integrated in numpy (dN/du = -(N . dT/du) T,
   fourth-order Runge-Kutta along the cubics); the quaternions equal the 3 x 3 matrices; the CSV
   table holds the same numbers.
3. Sweeps: every tube vertex lies on the profile's circle around its row's point, across the
   tangent; normals point out of the tube; a closed curve's tube meets itself; triangles are wound
   along their normals (PLY read here with numpy); the Khronos glTF-Validator reports zero errors
   and warnings on the .glb of every profile.
4. Bad input: the message names the profile or the curve, the exit status is 1, nothing is written.

No expected number comes from vkinterp. Exits 0 when everything holds; else prints what failed.
"""

import argparse
import csv
import json
import os
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mesh_outputs as mo  # noqa: E402 (the glTF-Validator, the PLY reader, the runner)

fail = mo.fail
run = mo.run


def hermite_job(rng):
    """A random space curve as hermite segments, near the origin, with its points and tangents."""
    n = 9
    t = np.linspace(0, 3 * np.pi, n)
    p = np.stack([np.cos(t) * (1 + 0.2 * t), np.sin(t), 0.3 * t - 1.4], axis=1) + 0.1 * rng.uniform(-1, 1, (n, 3))
    m = np.gradient(p, axis=0) + 0.1 * rng.uniform(-1, 1, (n, 3))
    p, m = p.astype(np.float32).astype(np.float64), m.astype(np.float32).astype(np.float64)
    job = {"curves": [{"type": "hermite", "samples_per_segment": 10, "points": p.tolist(), "tangents": m.tolist()}]}
    return job, p, m, 10


def cubic(p, m, samples):
    """r, r', r'', r''' of every row (S per segment and the last point), in float64."""
    rows = []
    for j in range(len(p) - 1):
        for k in range(samples + (1 if j == len(p) - 2 else 0)):
            rows.append((j, k / samples))
    out = np.zeros((4, len(rows), 3))
    for r, (j, u) in enumerate(rows):
        p0, p1, m0, m1 = p[j], p[j + 1], m[j], m[j + 1]
        w = [
            [2 * u**3 - 3 * u**2 + 1, -2 * u**3 + 3 * u**2, u**3 - 2 * u**2 + u, u**3 - u**2],
            [6 * u**2 - 6 * u, -6 * u**2 + 6 * u, 3 * u**2 - 4 * u + 1, 3 * u**2 - 2 * u],
            [12 * u - 6, -12 * u + 6, 6 * u - 4, 6 * u - 2],
            [12, -12, 6, 6],
        ]
        for d in range(4):
            out[d, r] = w[d][0] * p0 + w[d][1] * p1 + w[d][2] * m0 + w[d][3] * m1
    return out


def quaternion_matrix(q):
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], axis=1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], axis=1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], axis=1),
    ], axis=1)


def integrated_rmf(p, m, samples):
    """The rotation-minimizing normal at every row: the frame that does not turn about its
    tangent, dN/du = -(N . dT/du) T, integrated along each cubic by fourth-order Runge-Kutta from
    the documented start (+z across the first tangent)."""
    def derivatives(j, u):
        p0, p1, m0, m1 = p[j], p[j + 1], m[j], m[j + 1]
        d1 = (6 * u * u - 6 * u) * (p0 - p1) + (3 * u * u - 4 * u + 1) * m0 + (3 * u * u - 2 * u) * m1
        d2 = (12 * u - 6) * (p0 - p1) + (6 * u - 4) * m0 + (6 * u - 2) * m1
        return d1, d2

    def rate(j, u, n):
        d1, d2 = derivatives(j, u)
        speed = np.linalg.norm(d1)
        t = d1 / speed
        dt = (d2 - np.dot(d2, t) * t) / speed
        return -np.dot(n, dt) * t

    t0 = derivatives(0, 0.0)[0]
    t0 = t0 / np.linalg.norm(t0)
    n = np.array([0.0, 0.0, 1.0]) - t0[2] * t0
    n /= np.linalg.norm(n)
    out = [n]
    steps = 32
    for j in range(len(p) - 1):
        for k in range(samples):
            u0, du = k / samples, 1 / samples / steps
            for s in range(steps):
                u = u0 + s * du
                k1 = rate(j, u, n)
                k2 = rate(j, u + du / 2, n + du / 2 * k1)
                k3 = rate(j, u + du / 2, n + du / 2 * k2)
                k4 = rate(j, u + du, n + du * k3)
                n = n + du / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
                n /= np.linalg.norm(n)
            out.append(n)
    return np.array(out)


def check_frames(cli, folder, device, rng):
    job, p, m, samples = hermite_job(rng)
    path = os.path.join(folder, "curve.json")
    with open(path, "w") as f:
        json.dump(job, f)
    base = ["-q", "--device", device, "--validation", "frames", "--job", path]
    if run(cli, base + ["--frame", "frenet", "--as", "matrix", "--out", "frenet.npy"], folder).returncode:
        return
    d = cubic(p, m, samples)
    cross = np.cross(d[1], d[2])
    t = d[1] / np.linalg.norm(d[1], axis=1)[:, None]
    b = cross / np.linalg.norm(cross, axis=1)[:, None]
    n = np.cross(b, t)
    curvature = np.linalg.norm(cross, axis=1) / np.linalg.norm(d[1], axis=1) ** 3
    torsion = np.einsum("ij,ij->i", cross, d[3]) / np.einsum("ij,ij->i", cross, cross)
    frames = np.load(os.path.join(folder, "frenet.npy"))
    if frames.shape != (len(t), 3, 3):
        fail(f"frenet.npy has shape {frames.shape}, expected {(len(t), 3, 3)}")
        return
    got = {
        "tangent": frames[:, :, 0], "normal": frames[:, :, 1], "binormal": frames[:, :, 2],
        "position": np.load(os.path.join(folder, "frenet.position.npy")),
        "tangent.npy": np.load(os.path.join(folder, "frenet.tangent.npy")),
    }
    expected = {"tangent": t, "normal": n, "binormal": b, "position": d[0], "tangent.npy": t}
    # Float32 rows of points near the origin: the frames to a few 1e-6, r''' from two rows of r''.
    for name, budget in (("tangent", 1e-5), ("normal", 1e-4), ("binormal", 1e-4), ("position", 1e-5),
                         ("tangent.npy", 1e-5)):
        worst = np.abs(got[name] - expected[name]).max()
        print(f"frenet {name}: worst {worst:.2e} (budget {budget:.0e})")
        if worst > budget:
            fail(f"frenet {name}: {worst:.3e} from numpy's")
    for name, want, budget in (("curvature", curvature, 1e-4), ("torsion", torsion, 2e-3)):
        values = np.load(os.path.join(folder, f"frenet.{name}.npy"))
        worst = (np.abs(values - want) / np.abs(want).max()).max()
        print(f"frenet {name}: worst relative {worst:.2e} (budget {budget:.0e})")
        if worst > budget:
            fail(f"frenet {name}: {worst:.3e} from numpy's")

    # Rotation-minimizing frames, as quaternions and as matrices.
    for args in (["--out", "rmf.npy"], ["--as", "matrix", "--out", "rmf_m.npy"], ["--out", "rmf.csv"],
                 ["--frame", "frenet", "--out", "frenet_q.npy"]):
        run(cli, base + args, folder)
    q = np.load(os.path.join(folder, "rmf.npy"))
    mats = np.load(os.path.join(folder, "rmf_m.npy"))
    if np.abs(quaternion_matrix(q) - mats).max() > 2e-6:
        fail(f"rmf quaternions differ from the matrices by {np.abs(quaternion_matrix(q) - mats).max():.2e}")
    if np.abs(mats[:, :, 0] - t).max() > 1e-5:
        fail("rmf tangents differ from numpy's")
    orth = np.abs(np.einsum("rij,rik->rjk", mats, mats) - np.eye(3)).max()
    if orth > 1e-6:
        fail(f"rmf frames are orthonormal only to {orth:.2e}")
    reference = integrated_rmf(p, m, samples)
    worst = np.abs(mats[:, :, 1] - reference).max()
    frenet_gap = np.abs(quaternion_matrix(np.load(os.path.join(folder, "frenet_q.npy")))[:, :, 1] - reference).max()
    print(f"rmf normal: worst {worst:.2e} from the integrated frame (budget 1e-4); Frenet's: {frenet_gap:.2f}")
    if worst > 1e-4 or frenet_gap < 0.1:
        fail(f"rotation-minimizing normals {worst:.3e} from the integrated frame (Frenet's {frenet_gap:.3e})")
    with open(os.path.join(folder, "rmf.csv")) as f:
        table = list(csv.DictReader(f))
    if len(table) != len(q):
        fail(f"rmf.csv has {len(table)} rows, expected {len(q)}")
    else:
        csv_q = np.array([[float(r[k]) for k in ("qx", "qy", "qz", "qw")] for r in table])
        if not np.array_equal(csv_q.astype(np.float32), q):
            fail("rmf.csv's quaternions differ from rmf.npy")


def check_sweeps(cli, folder, device, source_dir):
    job = os.path.join(source_dir, "examples", "jobs", "tubes.json")
    radius, sides = 0.2, 12
    base = ["-q", "--device", device, "--validation"]
    run(cli, base + ["frames", "--job", job, "--as", "matrix", "--out", "tubes.npy"], folder)
    if run(cli, base + ["sweep", "--job", job, "--profile", f"circle:{radius}:{sides}", "--out", "tube.ply"],
           folder).returncode:
        return
    v, f = mo.read_ply(os.path.join(folder, "tube.ply"))
    x = np.load(os.path.join(folder, "tubes.position.npy"))
    frames = np.load(os.path.join(folder, "tubes.npy"))
    if len(v) != len(x) * sides:
        fail(f"tube.ply has {len(v)} vertices, expected {len(x)} rows x {sides}")
        return
    ring = v[:, :3].reshape(len(x), sides, 3) - x[:, None, :]
    distance = np.abs(np.linalg.norm(ring, axis=2) - radius).max()
    across = np.abs(np.einsum("rsi,ri->rs", ring, frames[:, :, 0])).max()
    outward = np.einsum("rsi,rsi->rs", ring, v[:, 3:].reshape(len(x), sides, 3)) / radius
    print(f"tube: {len(v)} vertices off the circle by {distance:.1e}, off the normal plane by {across:.1e}, "
          f"normals outward by at least {outward.min():.3f}")
    if distance > 1e-5 or across > 1e-5:
        fail(f"tube vertices off their circles: {distance:.2e}, {across:.2e}")
    if outward.min() < 0.95:
        fail(f"tube normals point into the tube: {outward.min():.3f}")
    # The closed curve (the first) meets itself: its last ring lies on its first.
    rows0 = 12 * 24 + 1
    seam = np.abs(v[(rows0 - 1) * sides:rows0 * sides] - v[:sides]).max()
    if seam > 1e-5:
        fail(f"the closed curve's tube misses itself by {seam:.2e}")
    tri = v[f["i"], :3]
    face = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    wound = np.einsum("ij,ij->i", face, v[f["i"], 3:].mean(axis=1)) > 0
    if not wound.all():
        fail(f"tube: {np.count_nonzero(~wound)} triangles wound against their normals")

    # A twist of other than whole turns: the closed curve's last ring does not lie on its first, and
    # no normal may be shared across that seam (each stays with the faces it belongs to).
    if run(cli, base + ["sweep", "--job", job, "--profile", "rectangle:0.4,0.1", "--twist", "90", "--out", "tw.ply"],
           folder).returncode == 0:
        v, f = mo.read_ply(os.path.join(folder, "tw.ply"))
        tri = v[f["i"], :3]
        face = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        face /= np.maximum(np.linalg.norm(face, axis=1, keepdims=True), 1e-30)
        agree = np.einsum("ijk,ik->ij", v[f["i"], 3:], face).min()
        print(f"twisted rectangle: every vertex normal within {np.degrees(np.arccos(min(1, agree))):.1f} degrees "
              "of its faces'")
        if agree < 0.95:
            fail(f"a twisted closed tube shares normals across its seam: {agree:.3f}")
    for profile, caps in (("circle:0.15", True), ("ellipse:0.3,0.1:16", False), ("rectangle:0.4,0.1", True),
                          ("line:0.5", False), ("polygon:0,0.3;-0.2,-0.2;0.25,-0.15", True)):
        args = ["sweep", "--job", job, "--profile", profile, "--out", "s.glb"] + (["--caps"] if caps else [])
        if run(cli, base + args, folder).returncode:
            continue
        issues = mo.validate_gltf(os.path.join(folder, "s.glb"))
        if issues is not None:
            print(f"glTF-Validator {profile}{' with caps' if caps else ''}: {issues['numErrors']} errors, "
                  f"{issues['numWarnings']} warnings, {issues['numInfos']} infos, {issues['numHints']} hints")
            if issues["numErrors"] or issues["numWarnings"]:
                fail(f"{profile}: glTF-Validator: {json.dumps(issues['messages'][:5])}")
    if run(cli, base + ["sweep", "--job", job, "--profile", "rectangle:0.4,0.1", "--out", "s.png"],
           folder).returncode == 0:
        with open(os.path.join(folder, "s.png"), "rb") as png:
            if png.read(8) != b"\x89PNG\r\n\x1a\n":
                fail("sweep --out s.png is not a PNG")


def check_bad_input(cli, folder, source_dir):
    job = os.path.join(source_dir, "examples", "jobs", "tubes.json")
    cases = [
        (["sweep", "--job", job, "--profile", "circle:-1", "--out", "bad.glb"],
         "--profile 'circle:-1': the radius '-1' is not a positive number"),
        (["sweep", "--job", job, "--profile", "circle:1:2", "--out", "bad.glb"],
         "--profile 'circle:1:2': the side count '2' is not a whole number from 3 to 4096"),
        (["sweep", "--job", job, "--profile", "star:1", "--out", "bad.glb"], "--profile 'star:1': the profiles are"),
        (["sweep", "--job", job, "--profile", "polygon:0,0;1,0;2,0", "--out", "bad.glb"],
         "the polygon encloses no area"),
        (["sweep", "--job", job, "--profile", "polygon:0,0;1,x;2,1", "--out", "bad.glb"], "corner 1 '1,x' is not X,Y"),
        (["sweep", "--job", job, "--profile", "line:1", "--caps", "--out", "bad.glb"], "--caps: an open profile"),
        (["sweep", "--job", job, "--profile", "circle:1", "--out", "bad.obj"], "--out 'bad.obj': write FILE.glb"),
        (["frames", "--job", job, "--up", "0,0", "--out", "bad.npy"], "--up '0,0': give a direction X,Y,Z"),
    ]
    series = os.path.join(folder, "series.json")
    with open(series, "w") as f:
        json.dump({"curves": [{"points": [[0, 0, 0], [1, 1, 1]]}, {"points": [[0], [1], [3]]}]}, f)
    cases.append((["frames", "--job", series, "--out", "bad.npy"],
                  "curve 1: frames are for curves of 2 or 3 components (x, y[, z]); the curve has 1"))
    cases.append((["sweep", "--job", series, "--profile", "circle:1", "--out", "bad.glb"], "curve 1: frames are"))
    for args, message in cases:
        r = run(cli, ["--device", "cpu"] + args, folder, expect=1)
        if message not in r.stderr:
            fail(f"vkinterp {' '.join(args)}: expected {message!r} in {r.stderr!r}")
    left = [name for name in os.listdir(folder) if name.startswith("bad")]
    if left:
        fail(f"refused commands left {left}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cli", type=os.path.abspath)
    parser.add_argument("--device", default="cpu")
    args = parser.parse_args()
    source_dir = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    rng = np.random.default_rng(23)
    with tempfile.TemporaryDirectory() as folder:
        check_frames(args.cli, folder, args.device, rng)
        check_sweeps(args.cli, folder, args.device, source_dir)
        check_bad_input(args.cli, folder, source_dir)
    if mo.failures:
        print(f"{len(mo.failures)} failure(s)")
        return 1
    print("all frame and sweep outputs agree")
    return 0


if __name__ == "__main__":
    sys.exit(main())
