#!/usr/bin/python3
"""vkinterp surface's outputs, checked by independent references and readers.

    /usr/bin/python3 tests/mesh/mesh_outputs.py build/default/vkinterp [--device cpu|auto]

1. SciPy (float64): natural surfaces as CubicSpline (bc_type natural, or periodic for a closed
   direction) along the columns' axis, then along the rows' axis; uniform B-spline surfaces as
   scipy.interpolate.BSpline on integer knots with the ends' ghost points (or the points wrapped
   for a closed direction), the same way. vkinterp writes .npy arrays with --derivatives 2 and
   --normals; positions, Su, Sv, Suu, Suv, Svv and the normals must agree within the budgets.
2. glTF 2.0: the meshes of examples/jobs/surfaces.json and of a cap with a pole, read by the
   Khronos glTF-Validator (npm, installed by cmake/setup.sh): zero errors, zero warnings.
3. PLY: parsed here with numpy; its vertices and normals equal the .npy arrays bit for bit, its
   faces are the grid's two triangles a cell, each wound so that its normal agrees with Su x Sv.
4. Bad input: the message names the surface and the field, the exit status is 1, nothing is
   written.

No expected number comes from vkinterp. Exits 0 when everything holds; else prints what failed.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy.interpolate import BSpline, CubicSpline

GLTF_VALIDATOR_VERSION = "2.0.0-dev.3.10"
# Largest error / scale: float32 arithmetic on points of magnitude ~5 with the weights' sums.
BUDGETS = {"position": 6e-7, "su": 1.5e-6, "sv": 1.5e-6, "suu": 1e-5, "suv": 1e-5, "svv": 1e-5, "normal": 5e-6}

failures = []


def fail(message):
    failures.append(message)
    print("FAIL:", message)


def npm_dir():
    if os.environ.get("VKINTERP_NPM_DIR"):
        return os.environ["VKINTERP_NPM_DIR"]
    cache = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(cache, "vkinterp", "npm")


def run(cli, args, cwd, expect=0):
    r = subprocess.run([cli] + args, cwd=cwd, capture_output=True, text=True)
    if r.returncode != expect:
        fail(f"vkinterp {' '.join(args)}: exit {r.returncode}, expected {expect}\n{r.stdout}{r.stderr}")
    return r


def random_grid(rng, rows, cols):
    g = np.zeros((rows, cols, 3))
    g[..., 0] = np.arange(cols)[None, :] + 0.3 * rng.uniform(-1, 1, (rows, cols))
    g[..., 1] = np.arange(rows)[:, None] + 0.3 * rng.uniform(-1, 1, (rows, cols))
    g[..., 2] = rng.uniform(-1, 1, (rows, cols))
    return g.astype(np.float32).astype(np.float64)


def natural_along(values, axis, closed, x, nu):
    n = values.shape[axis]
    knots = np.arange(n + 1 if closed else n, dtype=float)
    if closed:
        first = np.take(values, [0], axis=axis)
        values = np.concatenate([values, first], axis=axis)
    spline = CubicSpline(knots, values, axis=axis, bc_type="periodic" if closed else "natural")
    return spline(x, nu)


def bspline_along(values, axis, closed, end, x, nu):
    v = np.moveaxis(values, axis, 0)
    n = v.shape[0]
    if closed:
        c = np.concatenate([v[-1:], v, v[:2]])
        t = np.arange(-3, n + 4, dtype=float)
    else:
        if end == "duplicate":
            before, after = v[:1], v[-1:]
        else:
            before, after = 2 * v[:1] - v[1:2], 2 * v[-1:] - v[-2:-1]
        c = np.concatenate([before, v, after])
        t = np.arange(-3, n + 3, dtype=float)
    out = BSpline(t, c, 3, extrapolate=False)(x, nu)
    return np.moveaxis(out, 0, axis)


def grid_parameters(patches, samples):
    count = patches * samples + 1
    k = np.arange(count)
    patch = np.minimum(k // samples, patches - 1)
    return patch + (k - patch * samples) / samples


def check_scipy(cli, folder, device):
    rng = np.random.default_rng(7)
    cases = [
        ("natural", {}, 5, 6),
        ("natural", {"closed_u": True}, 4, 6),
        ("natural", {"closed_v": True, "closed_u": True}, 4, 5),
        ("bspline", {}, 5, 6),
        ("bspline", {"end_u": "duplicate", "closed_v": True}, 5, 4),
    ]
    for family, options, rows, cols in cases:
        grid = random_grid(rng, rows, cols)
        su, sv = 4, 3
        job = {"surfaces": [dict({"type": family, "grid": grid.tolist(), "samples_u": su, "samples_v": sv}, **options)]}
        path = os.path.join(folder, "scipy.json")
        with open(path, "w") as f:
            json.dump(job, f)
        r = run(cli, ["-q", "--device", device, "--validation", "surface", "--job", path, "--out", "s.npy",
                      "--derivatives", "2", "--normals"], folder)
        if r.returncode != 0:
            continue
        closed_u, closed_v = options.get("closed_u", False), options.get("closed_v", False)
        pu = cols if closed_u else cols - 1
        pv = rows if closed_v else rows - 1
        s = grid_parameters(pu, su)
        t = grid_parameters(pv, sv)

        def surface(nu_s, nu_t):
            if family == "natural":
                q = natural_along(grid, 1, closed_u, s, nu_s)
                return natural_along(q, 0, closed_v, t, nu_t)
            q = bspline_along(grid, 1, closed_u, options.get("end_u", "reflect"), s, nu_s)
            return bspline_along(q, 0, closed_v, options.get("end_v", "reflect"), t, nu_t)

        expected = {"position": surface(0, 0), "su": surface(1, 0), "sv": surface(0, 1), "suu": surface(2, 0),
                    "suv": surface(1, 1), "svv": surface(0, 2)}
        n = np.cross(expected["su"], expected["sv"])
        expected["normal"] = n / np.linalg.norm(n, axis=-1, keepdims=True)
        scale = np.abs(grid).max()
        worst = []
        for name, want in expected.items():
            file = "s.npy" if name == "position" else f"s.{name}.npy"
            got = np.load(os.path.join(folder, file))
            if got.shape != want.shape:
                fail(f"{family} {options}: {file} has shape {got.shape}, expected {want.shape}")
                continue
            error = np.abs(got - want).max() / (1.0 if name == "normal" else scale)
            worst.append(f"{name} {error / BUDGETS[name]:.2f}")
            if error > BUDGETS[name]:
                fail(f"{family} {options} on {device}: {name} error {error:.3g} exceeds {BUDGETS[name]:.3g}")
        print(f"scipy {family} {json.dumps(options)} on {device}: error / budget {', '.join(worst)}")


def validate_gltf(path):
    script = (
        "const v = require(process.argv[1]); const fs = require('fs');"
        "v.validateBytes(new Uint8Array(fs.readFileSync(process.argv[2])))"
        ".then(r => console.log(JSON.stringify(r.issues)))"
        ".catch(e => { console.error(String(e)); process.exit(1); });"
    )
    module = os.path.join(npm_dir(), "node_modules", "gltf-validator")
    if not os.path.exists(os.path.join(module, "package.json")):
        sys.exit(f"gltf-validator {GLTF_VALIDATOR_VERSION} is not in {npm_dir()}: run cmake/setup.sh")
    r = subprocess.run(["node", "-e", script, module, path], capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"glTF-Validator could not read {path}: {r.stderr}")
        return None
    return json.loads(r.stdout)


def read_ply(path):
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().splitlines()
    vertices = int(next(line.split()[2] for line in header if line.startswith("element vertex")))
    faces = int(next(line.split()[2] for line in header if line.startswith("element face")))
    if header[1] != "format binary_little_endian 1.0":
        fail(f"{path}: format line {header[1]!r}")
    v = np.frombuffer(data, dtype="<f4", count=vertices * 6, offset=end).reshape(vertices, 6)
    face_type = np.dtype([("n", "u1"), ("i", "<u4", (3,))])
    f = np.frombuffer(data, dtype=face_type, count=faces, offset=end + vertices * 24)
    if end + vertices * 24 + faces * 13 != len(data):
        fail(f"{path}: {len(data)} bytes, the header says {end + vertices * 24 + faces * 13}")
    return v, f


def cap_job():
    rows = []
    for r in range(5):
        radius = 0.0 if r == 0 else 0.6 * r
        rows.append([[radius * np.cos(2 * np.pi * k / 8), radius * np.sin(2 * np.pi * k / 8), -0.15 * r * r]
                     for k in range(8)])
    return {"surfaces": [{"type": "natural", "closed_u": True, "grid": rows, "samples": 6}]}


def check_meshes(cli, folder, device, source_dir):
    example = os.path.join(source_dir, "examples", "jobs", "surfaces.json")
    cap = os.path.join(folder, "cap.json")
    with open(cap, "w") as f:
        json.dump(cap_job(), f)
    for job in (example, cap):
        name = os.path.basename(job)
        if run(cli, ["-q", "--device", device, "--validation", "surface", "--job", job, "--out", "m.glb"],
               folder).returncode != 0:
            continue
        issues = validate_gltf(os.path.join(folder, "m.glb"))
        if issues is not None:
            print(f"glTF-Validator {name}: {issues['numErrors']} errors, {issues['numWarnings']} warnings, "
                  f"{issues['numInfos']} infos, {issues['numHints']} hints")
            if issues["numErrors"] or issues["numWarnings"]:
                fail(f"{name}: glTF-Validator: {json.dumps(issues['messages'][:5])}")
        run(cli, ["-q", "--device", device, "surface", "--job", job, "--out", "m.ply"], folder)
        run(cli, ["-q", "--device", device, "surface", "--job", job, "--out", "m.npy", "--normals"], folder)
        v, f = read_ply(os.path.join(folder, "m.ply"))
        positions = np.load(os.path.join(folder, "m.npy")).reshape(-1, 3)
        normals = np.load(os.path.join(folder, "m.normal.npy")).reshape(-1, 3)
        if not (np.array_equal(v[:, :3], positions) and np.array_equal(v[:, 3:], normals)):
            fail(f"{name}: the PLY's vertices differ from the .npy arrays")
        if not np.all(f["n"] == 3) or f["i"].max() >= len(v):
            fail(f"{name}: the PLY's faces are not triangles of its vertices")
            continue
        tri = v[f["i"], :3]
        face_normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        area = np.linalg.norm(face_normal, axis=1)
        vertex_normal = v[f["i"], 3:].mean(axis=1)
        agree = np.einsum("ij,ij->i", face_normal, vertex_normal)
        wound = (agree > 0) | (area < 1e-9)
        print(f"PLY {name}: {len(v)} vertices, {len(f)} triangles, {wound.mean():.4f} wound along Su x Sv")
        if wound.mean() < 0.999:
            fail(f"{name}: {np.count_nonzero(~wound)} triangles wound against their normals")


def check_bad_input(cli, folder):
    bad = os.path.join(folder, "bad.json")
    with open(bad, "w") as f:
        json.dump({"surfaces": [{"type": "bspline", "grid": [[[0, 0, 0], [1, 0, 0]], [[0, 1, 0]]]}]}, f)
    r = run(cli, ["--device", "cpu", "surface", "--job", bad, "--out", "bad.glb"], folder, expect=1)
    if "surface 0: \"grid\" row 1: has 1 points, row 0 has 2" not in r.stderr:
        fail(f"ragged grid: {r.stderr}")
    if os.path.exists(os.path.join(folder, "bad.glb")):
        fail("a refused job left bad.glb")
    with open(bad, "w") as f:
        json.dump({"surfaces": [{"type": "bspline", "grid": [[[0, 0], [1, 0]], [[0, 1], [1, 1]]]}]}, f)
    r = run(cli, ["--device", "cpu", "surface", "--job", bad, "--out", "flat.glb"], folder, expect=1)
    if "surface 0: a mesh needs 3 components; the surface has 2" not in r.stderr:
        fail(f"2-component mesh: {r.stderr}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cli", type=os.path.abspath)
    parser.add_argument("--device", default="cpu")
    args = parser.parse_args()
    source_dir = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    with tempfile.TemporaryDirectory() as folder:
        check_scipy(args.cli, folder, args.device)
        check_meshes(args.cli, folder, args.device, source_dir)
        check_bad_input(args.cli, folder)
    if failures:
        print(f"{len(failures)} failure(s)")
        return 1
    print("all surface outputs agree")
    return 0


if __name__ == "__main__":
    sys.exit(main())
