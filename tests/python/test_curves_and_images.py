"""What SciPy lacks, against references written here from the published definitions: Catmull-Rom
(uniform: the matrix form; centripetal and chordal: Barry and Goldman's pyramid, as Yuksel et al.
give it), Kochanek-Bartels (their tangents), Steffen's monotone slopes (1990) handed to SciPy's
CubicHermiteSpline, arc lengths and equal-arc-length resampling, gradients and upscales."""

import os

import numpy as np
import pytest
import scipy.interpolate as si

import vkinterp

DEVICE = os.environ.get("VKINTERP_TEST_DEVICE", "cpu")


@pytest.fixture(autouse=True)
def no_validation_messages():
    yield
    if DEVICE != "cpu":
        assert vkinterp._vkinterp.validation_messages(DEVICE) == []


def barry_goldman(p0, p1, p2, p3, u, alpha):
    """The Catmull-Rom segment from p1 to p2 with knot exponent alpha, at u in [0, 1]."""
    t0 = 0.0
    t1 = t0 + np.linalg.norm(p1 - p0) ** alpha
    t2 = t1 + np.linalg.norm(p2 - p1) ** alpha
    t3 = t2 + np.linalg.norm(p3 - p2) ** alpha
    t = (t1 + u * (t2 - t1))[:, None]
    a1 = (t1 - t) / (t1 - t0) * p0 + (t - t0) / (t1 - t0) * p1
    a2 = (t2 - t) / (t2 - t1) * p1 + (t - t1) / (t2 - t1) * p2
    a3 = (t3 - t) / (t3 - t2) * p2 + (t - t2) / (t3 - t2) * p3
    b1 = (t2 - t) / (t2 - t0) * a1 + (t - t0) / (t2 - t0) * a2
    b2 = (t3 - t) / (t3 - t1) * a2 + (t - t1) / (t3 - t1) * a3
    return (t2 - t) / (t2 - t1) * b1 + (t - t1) / (t2 - t1) * b2


def hermite(p0, p1, m0, m1, u):
    u = u[:, None]
    return ((2 * u**3 - 3 * u**2 + 1) * p0 + (u**3 - 2 * u**2 + u) * m0 + (-2 * u**3 + 3 * u**2) * p1
            + (u**3 - u**2) * m1)


@pytest.mark.parametrize("alpha", [0.0, 0.5, 1.0])
def test_catmull_rom_is_barry_and_goldmans(alpha):
    rng = np.random.default_rng(1)
    p = rng.normal(size=(8, 3))
    c = vkinterp.CatmullRom(p, alpha=alpha, device=DEVICE)
    u = rng.uniform(0, 1, 50)
    for j in range(1, 6):  # interior segments: their four points are all given
        got = c(j + u)
        want = barry_goldman(p[j - 1], p[j], p[j + 1], p[j + 2], u, alpha)
        assert np.allclose(got, want, rtol=0, atol=2e-6 * np.abs(p).max() * 8), (alpha, j)
    if alpha == 0:  # the uniform one is the matrix form 0.5 [P0 P1 P2 P3] M [1 u u^2 u^3]
        j, uu = 2, u[:, None]
        p0, p1, p2, p3 = p[j - 1:j + 3]
        want = 0.5 * (2 * p1 + (-p0 + p2) * uu + (2 * p0 - 5 * p1 + 4 * p2 - p3) * uu**2
                      + (-p0 + 3 * p1 - 3 * p2 + p3) * uu**3)
        assert np.allclose(c(j + u), want, rtol=0, atol=1e-5)
        d = 0.5 * ((-p0 + p2) + 2 * (2 * p0 - 5 * p1 + 4 * p2 - p3) * uu + 3 * (-p0 + 3 * p1 - 3 * p2 + p3) * uu**2)
        assert np.allclose(c(j + u, nu=1), d, rtol=0, atol=1e-5)


def test_kochanek_bartels_tangents():
    rng = np.random.default_rng(2)
    p = rng.normal(size=(7, 2))
    t, cc, b = rng.uniform(-0.8, 0.8, 7), rng.uniform(-0.8, 0.8, 7), rng.uniform(-0.8, 0.8, 7)
    k = vkinterp.KochanekBartels(p, tension=t, continuity=cc, bias=b, device=DEVICE)
    u = rng.uniform(0, 1, 40)
    for j in range(1, 5):
        def out(i):  # the tangent leaving point i
            return ((1 - t[i]) * (1 + b[i]) * (1 + cc[i]) / 2 * (p[i] - p[i - 1])
                    + (1 - t[i]) * (1 - b[i]) * (1 - cc[i]) / 2 * (p[i + 1] - p[i]))

        def into(i):  # the tangent arriving at point i
            return ((1 - t[i]) * (1 + b[i]) * (1 - cc[i]) / 2 * (p[i] - p[i - 1])
                    + (1 - t[i]) * (1 - b[i]) * (1 + cc[i]) / 2 * (p[i + 1] - p[i]))

        want = hermite(p[j], p[j + 1], out(j), into(j + 1), u)
        assert np.allclose(k(j + u), want, rtol=0, atol=1e-5), j
    plain = vkinterp.KochanekBartels(p, device=DEVICE)
    assert np.allclose(plain.sample(8), vkinterp.CatmullRom(p, alpha=0, device=DEVICE).sample(8), atol=1e-6)


def test_monotone_is_steffens():
    rng = np.random.default_rng(3)
    x = np.cumsum(rng.uniform(0.2, 2, 30))
    y = np.cumsum(rng.normal(size=30))
    h, s = np.diff(x), np.diff(y) / np.diff(x)
    pm = (s[:-1] * h[1:] + s[1:] * h[:-1]) / (h[:-1] + h[1:])
    slopes = np.zeros(30)
    slopes[1:-1] = (np.sign(s[:-1]) + np.sign(s[1:])) * np.minimum.reduce([np.abs(s[:-1]), np.abs(s[1:]),
                                                                             0.5 * np.abs(pm)])
    want = si.CubicHermiteSpline(x, y, slopes)
    q = rng.uniform(x[1], x[-2], 300)  # the interior pieces: no end slope involved
    got = vkinterp.Monotone(x, y, device=DEVICE)
    assert np.allclose(got(q), want(q), rtol=0, atol=1e-5 * np.abs(y).max())
    assert np.allclose(got(q, 1), want(q, 1), rtol=0, atol=1e-4 * np.abs(s).max())


def test_arc_length_and_resampling():
    # Collinear, evenly spaced points: the uniform spline is the straight line itself.
    line = np.linspace([0.0, 0.0, 0.0], [3.0, 4.0, 12.0], 9)
    length, bound = vkinterp.CatmullRom(line, alpha=0, device=DEVICE).arc_length(error_bound=True)
    assert abs(length - 13.0) <= max(bound, 1e-5) + 1e-5
    # A closed curve through 12 points of a circle: its length against a fine polyline of the
    # reference formula.
    a = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    ring = np.stack([np.cos(a), np.sin(a)], axis=1) * 5
    c = vkinterp.CatmullRom(ring, alpha=0.5, closed=True, device=DEVICE)
    u = np.linspace(0, 1, 4001)
    poly = 0.0
    for j in range(12):
        seg = barry_goldman(ring[j - 1], ring[j], ring[(j + 1) % 12], ring[(j + 2) % 12], u, 0.5)
        poly += np.linalg.norm(np.diff(seg, axis=0), axis=1).sum()
    assert abs(c.arc_length() - poly) < 1e-4 * poly
    # Resampling: equal chords, the ends kept.
    i = np.arange(6.0)
    r = vkinterp.CatmullRom(np.stack([i, np.sin(0.7 * i)], axis=1), device=DEVICE)  # a smooth path
    pts = r.resample(400)
    chords = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    assert chords.std() < 1e-3 * chords.mean()
    assert np.allclose(pts[0], r(np.array([0.0]))[0]) and np.allclose(pts[-1], r(np.array([5.0]))[0], atol=1e-5)
    assert abs(chords.sum() - r.arc_length()) < 1e-3 * r.arc_length()


def test_batches_of_curves_keep_their_shape():
    p = np.random.default_rng(5).normal(size=(2, 3, 6, 4))
    c = vkinterp.CatmullRom(p, device=DEVICE)
    assert c(np.zeros((5, 2))).shape == (2, 3, 5, 2, 4)
    assert c.sample(4).shape == (2, 3, 21, 4) and c.arc_length().shape == (2, 3)
    single = vkinterp.CatmullRom(p[1, 2], device=DEVICE)
    assert np.array_equal(single.sample(4), c.sample(4)[1, 2])


def test_gradient_and_upscale_arrays():
    g = vkinterp.gradient("red, blue", width=64, method="linear", space="srgb", raw=True, device=DEVICE)
    t = (np.arange(64) + 0.5) / 64
    assert g.shape == (1, 64, 4) and g.dtype == np.float32
    assert np.allclose(g[0, :, 0], 1 - t, atol=1e-6) and np.allclose(g[0, :, 2], t, atol=1e-6)
    pixels = vkinterp.gradient(css="linear-gradient(to right, red, blue)", width=16, height=3, bits=16,
                               device=DEVICE)
    assert pixels.shape == (3, 16, 4) and pixels.dtype == np.uint16 and (pixels[..., 3] == 65535).all()
    flat = np.full((5, 7, 3), 90, dtype=np.uint8)
    for method in ("nearest", "linear", "cubic", "artifact-free"):
        up = vkinterp.upscale(flat, 3, method=method, device=DEVICE)
        assert up.shape == (15, 21, 4) and up.dtype == np.uint8
        assert (up[..., :3] == 90).all() and (up[..., 3] == 255).all(), method


def test_bad_input_is_a_value_error():
    with pytest.raises(ValueError, match="1 to 4 components"):
        vkinterp.CatmullRom(np.zeros((4, 5)), device=DEVICE)
    with pytest.raises(ValueError, match="stop 1: colour 'bluish' is not a colour"):
        vkinterp.gradient("red, bluish", device=DEVICE)
    with pytest.raises(ValueError, match="upscale: scale 0.5"):
        vkinterp.upscale(np.zeros((4, 4, 4), np.uint8), 0.5, device=DEVICE)
    with pytest.raises(ValueError, match="gradient takes stops or css"):
        vkinterp.gradient()


@pytest.mark.parametrize("cls", [vkinterp.CatmullRom, vkinterp.KochanekBartels])
def test_replan_leaves_the_old_path_c1_through_the_new_points(cls):
    old = cls(np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.0], [3.0, 1.0], [4.0, 0.0]]), device=DEVICE)
    at, ratio = 1.3, 0.5
    new_points = np.array([[2.5, 2.0], [3.5, 2.5]])
    new = old.replan(at, new_points, duration_ratio=ratio)
    here, velocity = old(np.array([at]))[0], old(np.array([at]), nu=1)[0]
    assert np.allclose(new(np.array([0.0]))[0], here, atol=1e-6)
    assert np.allclose(new(np.array([0.0]), nu=1)[0], ratio * velocity, atol=1e-5)  # C1, time rescaled
    assert np.allclose(new(np.array([1.0, 2.0])), new_points, atol=1e-6)  # through the new points
    assert new.segments == 2 and old.segments == 4
    with pytest.raises(ValueError, match="replan takes one curve"):
        cls(np.zeros((2, 4, 2)), device=DEVICE).replan(0.5, new_points)


def scipy_bspline(p, closed, end):
    """SciPy's cubic B-spline with integer knots over p (n, k) and the ghost points vkinterp's ends
    give, as a function of s."""
    if closed:
        q = np.concatenate([p[-1:], p, p[:2]])
    elif end == "duplicate":
        q = np.concatenate([p[:1], p, p[-1:]])
    else:
        q = np.concatenate([2 * p[:1] - p[1:2], p, 2 * p[-1:] - p[-2:-1]])
    return si.BSpline(np.arange(-3, len(q) + 1, dtype=float), q, 3)


@pytest.mark.parametrize("closed,end", [(False, ""), (False, "duplicate"), (True, "")])
def test_bspline_is_scipys_with_the_ghost_points(closed, end):
    rng = np.random.default_rng(11)
    p = rng.normal(size=(3, 9, 3))
    c = vkinterp.BSpline(p, closed=closed, end=end, device=DEVICE)
    s = np.sort(rng.uniform(0, c.segments, 60))
    scale = np.abs(p).max()
    for nu in range(3):
        got = c(s, nu=nu)
        for i in range(p.shape[0]):
            want = scipy_bspline(p[i], closed, end).derivative(nu)(s) if nu else scipy_bspline(p[i], closed, end)(s)
            assert np.allclose(got[i], want, rtol=0, atol=4e-6 * scale * 4**nu), (closed, end, nu, i)
    if not closed and end == "":  # reflected ends: the curve starts and ends at the end points
        ends = c(np.array([0.0, c.segments]))
        assert np.allclose(ends[:, 0], p[:, 0], atol=1e-5) and np.allclose(ends[:, 1], p[:, -1], atol=1e-5)


@pytest.mark.parametrize("closed,end", [(False, "natural"), (False, "not-a-knot"), (True, "natural")])
def test_natural_spline_is_scipys_cubic_spline_at_integer_parameters(closed, end):
    rng = np.random.default_rng(12)
    p = rng.normal(size=(2, 10, 2))
    c = vkinterp.NaturalSpline(p, closed=closed, end=end, device=DEVICE)
    n = p.shape[1]
    s = rng.uniform(0, c.segments, 80)
    scale = np.abs(p).max()
    for i in range(p.shape[0]):
        if closed:
            ref = si.CubicSpline(np.arange(n + 1), np.concatenate([p[i], p[i, :1]]), bc_type="periodic")
        else:
            ref = si.CubicSpline(np.arange(n), p[i], bc_type=end)
        for nu in range(3):
            assert np.allclose(c(s, nu=nu)[i], ref(s, nu), rtol=0, atol=2e-5 * scale * 4**nu), (closed, end, nu, i)
    assert np.allclose(c(np.arange(float(n)))[:, :n], p, atol=1e-5)  # through the points
    with pytest.raises(ValueError, match="NaturalSpline takes"):
        vkinterp.NaturalSpline(p, end="clamped", device=DEVICE)


def test_surface_is_scipys_natural_spline_along_each_axis():
    rng = np.random.default_rng(5)
    grid = rng.uniform(-1, 1, (5, 6, 3)).astype(np.float32)
    s = vkinterp.surface(grid, type="natural", samples_u=4, samples_v=3, derivatives=2, normals=True, device=DEVICE)
    u = np.arange(5 * 4 + 1) / 4
    v = np.arange(4 * 3 + 1) / 3

    def expected(nu, nv):
        along_u = si.CubicSpline(np.arange(6), grid.astype(np.float64), axis=1, bc_type="natural")(u, nu)
        return si.CubicSpline(np.arange(5), along_u, axis=0, bc_type="natural")(v, nv)

    for name, (nu, nv) in {"position": (0, 0), "su": (1, 0), "sv": (0, 1), "suu": (2, 0), "suv": (1, 1),
                           "svv": (0, 2)}.items():
        assert s[name].shape == (13, 21, 3) and s[name].dtype == np.float32
        np.testing.assert_allclose(s[name], expected(nu, nv), atol=2e-5, err_msg=name)
    n = np.cross(expected(1, 0), expected(0, 1))
    np.testing.assert_allclose(s["normal"], n / np.linalg.norm(n, axis=-1, keepdims=True), atol=2e-5)
    # At (u, v) pairs: the grid's own samples.
    pairs = vkinterp.surface(grid, type="natural", at_uv=[[0.25, 1 / 3], [5, 4]], device=DEVICE)["position"]
    np.testing.assert_array_equal(pairs, s["position"][[1, 12], [1, 20]])
    with pytest.raises(ValueError, match="surface 0: 6 columns: an open bezier surface needs 3m \\+ 1"):
        vkinterp.surface(grid, type="bezier", device=DEVICE)


def test_frames_are_scipys_frenet_frames():
    # A natural spline's frames against SciPy's CubicSpline, whose derivatives (to the third)
    # give the Frenet frame, curvature and torsion; rotation-minimizing frames are orthonormal,
    # start from +z across the tangent and turn less about the tangent than the Frenet frames.
    rng = np.random.default_rng(9)
    t = np.linspace(0, 3 * np.pi, 10)
    p = np.stack([np.cos(t), np.sin(t), 0.25 * t], axis=1) + 0.05 * rng.uniform(-1, 1, (10, 3))
    p = np.stack([p, p[:, [1, 0, 2]]]).astype(np.float32)  # a batch of two
    c = vkinterp.NaturalSpline(p, device=DEVICE)
    f = c.frames(6, type="frenet")
    s = np.arange(9 * 6 + 1) / 6
    for i in range(2):
        ref = si.CubicSpline(np.arange(10), p[i].astype(np.float64), bc_type="natural")
        d1, d2, d3 = ref(s, 1), ref(s, 2), ref(s, 3)
        cross = np.cross(d1, d2)
        tangent = d1 / np.linalg.norm(d1, axis=1, keepdims=True)
        # The natural ends have r'' = 0: no Frenet frame there (docs/FRAMES.md says what they take).
        inner = np.linalg.norm(cross, axis=1) > 1e-3 * np.linalg.norm(d1, axis=1) ** 2
        assert inner.sum() == len(s) - 2
        binormal = cross[inner] / np.linalg.norm(cross[inner], axis=1, keepdims=True)
        np.testing.assert_allclose(f["position"][i], ref(s), atol=2e-6)
        np.testing.assert_allclose(f["tangent"][i], tangent, atol=1e-5)
        np.testing.assert_allclose(f["binormal"][i][inner], binormal, atol=1e-4)
        np.testing.assert_allclose(f["normal"][i][inner], np.cross(binormal, tangent[inner]), atol=1e-4)
        kappa = np.linalg.norm(cross, axis=1) / np.linalg.norm(d1, axis=1) ** 3
        tau = np.einsum("ij,ij->i", cross[inner], d3[inner]) / np.einsum("ij,ij->i", cross[inner], cross[inner])
        np.testing.assert_allclose(f["curvature"][i], kappa, rtol=1e-4, atol=1e-6)
        np.testing.assert_allclose(f["torsion"][i][inner], tau, atol=2e-3 * np.abs(tau).max())
        np.testing.assert_array_equal(f["torsion"][i][~inner], 0)
    assert f["quaternion"].shape == (2, 55, 4) and f["quaternion"].dtype == np.float32
    # The quaternions rotate x, y, z onto the columns.
    q = f["quaternion"][0].astype(np.float64)
    x, y, z, w = q.T
    rotated_x = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w)], axis=1)
    np.testing.assert_allclose(rotated_x, f["tangent"][0], atol=2e-6)
    r = c.frames(6)
    np.testing.assert_allclose(r["tangent"], f["tangent"], atol=0)
    start = np.array([0.0, 0.0, 1.0]) - r["tangent"][0, 0, 2] * r["tangent"][0, 0]
    np.testing.assert_allclose(r["normal"][0, 0], start / np.linalg.norm(start), atol=1e-6)
    frame = np.stack([r["tangent"], r["normal"], r["binormal"]], axis=-1)
    np.testing.assert_allclose(np.einsum("...ji,...jk->...ik", frame, frame), np.broadcast_to(np.eye(3), frame.shape),
                               atol=1e-6)

    def turn(fr):  # the angle each step turns about the tangent
        return np.abs(np.einsum("ij,ij->i", fr["normal"][0][1:], fr["binormal"][0][:-1])).sum()

    assert turn(r) < 0.1 * turn(f)
    # At given parameters: the same frames as on the grid.
    at = c.frames(s=[0.5, 3.0], type="frenet")
    np.testing.assert_allclose(at["normal"][:, 1], f["normal"][:, 18], atol=1e-6)
    with pytest.raises(ValueError, match="curve 0: frames are for curves of 2 or 3 components"):
        vkinterp.CatmullRom(p[0, :, :1], device=DEVICE).frames()
    with pytest.raises(ValueError, match="frames are 'rmf'"):
        c.frames(type="bishop")
    with pytest.raises(ValueError, match="not all 0"):
        c.frames(up=(0, 0, 0))
