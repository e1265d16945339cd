"""vkinterp's SciPy-shaped classes against SciPy itself (Debian's numpy 1.24 and SciPy 1.10), on
seeded random batches of series on uneven abscissae: every class and bc_type, nu 0 to 2,
extrapolation on and off, axis 0 and -1, 1-D and N-D y. The budgets are those of
tests/scipy/scipy_agreement.py (float32 arithmetic on float64 data, derived there), which this
file imports. Runs under ctest (python.ScipyShapedClasses) on VKINTERP_TEST_DEVICE (cpu, or auto
under the validation layer: any message fails).
"""

import os
import pickle
import sys

import numpy as np
import pytest
import scipy.interpolate as si

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "scipy"))
from scipy_agreement import budgets  # noqa: E402

import vkinterp  # noqa: E402

DEVICE = os.environ.get("VKINTERP_TEST_DEVICE", "cpu")


def series(seed, n=40, shape=(3,)):
    rng = np.random.default_rng(seed)
    x = np.concatenate([[0.0], np.cumsum(rng.uniform(0.1, 2.0, n - 1))]) + rng.choice([0.0, -20.0, 100.0])
    y = rng.normal(size=(n,) + shape).cumsum(axis=0)
    return rng, x, y


def queries(rng, x, beyond):
    span = x[-1] - x[0]
    parts = [rng.uniform(x[0], x[-1], 150), x]
    if beyond:
        parts += [rng.uniform(x[0] - 0.2 * span, x[0], 25), rng.uniform(x[-1], x[-1] + 0.2 * span, 25)]
    return np.concatenate(parts)


def check(got, pp, x, y, q, mode="cubic", wrap=False):
    """got[nu]: (m, k) float32 values of vkinterp for nu = 0, 1, 2, against pp, within budget."""
    qe = x[0] + np.mod(q - x[0], x[-1] - x[0]) if wrap else q
    prim = np.stack([pp(qe, nu, extrapolate=True).reshape(q.size, -1) for nu in range(3)])
    u = np.zeros(q.size)
    h = np.diff(x)
    if not wrap:
        u[q < x[0]] = (x[0] - q[q < x[0]]) / h[0]
        u[q > x[-1]] = (q[q > x[-1]] - x[-1]) / h[-1]
    budget = budgets(pp, x, y.reshape(x.size, -1), qe, mode, prim, u)
    for nu in range(3):
        g = np.asarray(got[nu], dtype=np.float64).reshape(q.size, -1)
        err = np.abs(g - prim[nu])
        worst = np.unravel_index(np.argmax(err / budget[nu]), err.shape)
        assert np.all(err <= budget[nu]), (
            f"nu {nu}: query {q[worst[0]]!r} series {worst[1]}: vkinterp {g[worst]!r}, SciPy {prim[nu][worst]!r}, "
            f"budget {budget[nu][worst[0], 0]:.3g}")


@pytest.fixture(autouse=True)
def no_validation_messages():
    yield
    if DEVICE != "cpu":
        assert vkinterp._vkinterp.validation_messages(DEVICE) == []


BC_CASES = ["not-a-knot", "natural", "clamped", "pairs-1", "pairs-2", "pairs-2-values", "slope-curvature",
            "natural-not-a-knot", "curvature-clamped", "not-a-knot-slope"]


def bc_of(name, rng):
    v = lambda: rng.normal(size=3)  # noqa: E731
    return {"pairs-1": ((1, v()), (1, v())), "pairs-2": ((2, np.zeros(3)), (2, np.zeros(3))),
            "pairs-2-values": ((2, v()), (2, v())), "slope-curvature": ((1, v()), (2, v())),
            "natural-not-a-knot": ("natural", "not-a-knot"), "curvature-clamped": ((2, v()), "clamped"),
            "not-a-knot-slope": ("not-a-knot", (1, v()))}.get(name, name)


@pytest.mark.parametrize("bc", BC_CASES)
@pytest.mark.parametrize("seed", [1, 2])
def test_cubic_spline(bc, seed):
    rng, x, y = series(seed)
    bc_type = bc_of(bc, rng)
    ours = vkinterp.CubicSpline(x, y, bc_type=bc_type, device=DEVICE)
    theirs = si.CubicSpline(x, y, bc_type=bc_type)
    q = queries(rng, x, beyond=True)
    check([ours(q, nu) for nu in range(3)], theirs, x, y, q)


def test_cubic_spline_periodic():
    rng, x, y = series(3)
    y[-1] = y[0]
    ours = vkinterp.CubicSpline(x, y, bc_type="periodic", device=DEVICE)
    theirs = si.CubicSpline(x, y, bc_type="periodic")
    span = x[-1] - x[0]
    q = np.concatenate([queries(rng, x, beyond=False), rng.uniform(x[0] - 1.5 * span, x[-1] + 1.5 * span, 60)])
    check([ours(q, nu) for nu in range(3)], theirs, x, y, q, mode="periodic", wrap=True)


@pytest.mark.parametrize("cls", ["PchipInterpolator", "Akima1DInterpolator", "CubicHermiteSpline"])
def test_other_classes(cls):
    rng, x, y = series(4)
    args = (x, y, rng.normal(size=y.shape)) if cls == "CubicHermiteSpline" else (x, y)
    ours = getattr(vkinterp, cls)(*args, device=DEVICE)
    theirs = getattr(si, cls)(*args)
    q = queries(rng, x, beyond=cls != "Akima1DInterpolator")
    check([ours(q, nu) for nu in range(3)], theirs, x, y, q)


def test_akima_does_not_extrapolate_unless_asked():
    rng, x, y = series(5)
    q = np.array([x[0] - 1, x[0], x[-1], x[-1] + 1])
    got = vkinterp.Akima1DInterpolator(x, y, device=DEVICE)(q)
    assert np.isnan(got[[0, 3]]).all() and not np.isnan(got[[1, 2]]).any()
    assert np.array_equal(np.isnan(got), np.isnan(si.Akima1DInterpolator(x, y)(q)))
    inside = vkinterp.PchipInterpolator(x, y, extrapolate=False, device=DEVICE)(q)
    assert np.isnan(inside[[0, 3]]).all()


@pytest.mark.parametrize("axis", [0, 1, -1])
def test_axes_and_shapes(axis):
    rng, x, y = series(6, shape=(2, 5))
    y = np.moveaxis(y, 0, axis)
    q = rng.uniform(x[0], x[-1], (4, 7))
    ours = vkinterp.CubicSpline(x, y, axis=axis, device=DEVICE)(q)
    theirs = si.CubicSpline(x, y, axis=axis)(q)
    assert ours.shape == theirs.shape and ours.dtype == np.float32
    assert np.allclose(ours, theirs, rtol=0, atol=1e-4 * np.abs(y).max())


def test_one_series_and_derivative_objects():
    rng, x, y = series(7, shape=())
    q = queries(rng, x, beyond=False)
    s = vkinterp.CubicSpline(x, y, device=DEVICE)
    d = s.derivative()
    assert np.array_equal(d(q), s(q, 1)) and np.array_equal(d.derivative()(q), s(q, 2))
    assert s(q).shape == q.shape
    check([s(q, nu)[:, None] for nu in range(3)], si.CubicSpline(x, y[:, None]), x, y[:, None], q)
    with pytest.raises(ValueError, match="up to the second"):
        d.derivative(2)


@pytest.mark.parametrize("cls", ["CubicSpline", "PchipInterpolator", "Akima1DInterpolator", "Monotone"])
def test_an_object_evaluated_again_gives_a_new_objects_values(cls):
    # Prepared at the second call (the slopes, a natural spline's solved, made once), an object
    # gives at later calls, at other points and other derivatives, what a new object gives there,
    # bit for bit on the CPU reference and lavapipe (a first call solves a natural spline on the
    # device, a preparation with the CPU reference's sweeps: elsewhere within 4 ULPs of scale).
    # y float32 with the points along the last axis is read in place until the preparation,
    # which copies it: changing it afterwards changes nothing.
    exact = DEVICE == "cpu" or "llvmpipe" in vkinterp.device_name(DEVICE)

    def same(a, b):
        if exact:
            return np.array_equal(a, b, equal_nan=True)
        return np.allclose(a, b, rtol=0, atol=4 * np.finfo(np.float32).eps * np.nanmax(np.abs(b)), equal_nan=True)

    rng, x, y = series(11, shape=(4,))
    y = np.ascontiguousarray(y.T, dtype=np.float32)  # (series, points): borrowed, not copied
    make = getattr(vkinterp, cls)
    first, second = queries(rng, x, beyond=False), queries(rng, x, beyond=True)
    s = make(x, y, axis=-1, device=DEVICE)
    assert np.shares_memory(s._y, y)
    s(first)
    assert not s._prepared
    d = s.derivative()
    later = [s(second, nu) for nu in range(3)] + [s(second, extrapolate=False)]
    e = s.derivative()
    assert s._prepared and d._prepared is s._prepared and e._prepared is s._prepared  # one preparation
    fresh = [make(x, y, axis=-1, device=DEVICE)(second, nu) for nu in range(3)] + [
        make(x, y, axis=-1, device=DEVICE)(second, extrapolate=False)]
    for a, b in zip(later, fresh):
        assert same(a, b)
    assert same(e(second), fresh[1])
    # A pickled object (multiprocessing, Dask) is prepared again where it lands.
    assert same(pickle.loads(pickle.dumps(s))(second), fresh[0])
    y[:] = 0
    assert same(s(second), fresh[0])
    assert not np.array_equal(make(x, y, axis=-1, device=DEVICE)(second), fresh[0], equal_nan=True)


def test_a_periodic_spline_is_evaluated_at_every_call_without_preparation():
    rng, x, y = series(12, shape=(3,))
    y[-1] = y[0]
    q = queries(rng, x, beyond=True)
    s = vkinterp.CubicSpline(x, y, bc_type="periodic", device=DEVICE)
    values = [s(q) for _ in range(3)]
    assert s._prepared is False
    assert all(np.array_equal(v, values[0]) for v in values)


def test_bad_input_names_the_datum():
    x = np.array([0.0, 1.0, 1.0, 2.0])
    with pytest.raises(ValueError, match=r"strictly increasing: x\[2\] = 1.0 follows x\[1\] = 1.0"):
        vkinterp.CubicSpline(x, np.zeros(4), device=DEVICE)
    with pytest.raises(ValueError, match="x has 3 points but y has 4"):
        vkinterp.PchipInterpolator([0, 1, 2], np.zeros(4), device=DEVICE)
    with pytest.raises(ValueError, match="series 1 ends at"):
        vkinterp.CubicSpline([0, 1, 2], [[0, 0], [1, 1], [0, 2]], bc_type="periodic", device=DEVICE)
    with pytest.raises(ValueError, match="first end 3: not-a-knot, natural, clamped"):
        vkinterp.CubicSpline([0, 1, 2, 3], np.zeros(4), bc_type=((3, 0), (1, 0)), device=DEVICE)
    with pytest.raises(ValueError, match="first end 'periodic': not-a-knot, natural, clamped"):
        vkinterp.CubicSpline([0, 1, 2, 3], np.zeros(4), bc_type=("periodic", "natural"), device=DEVICE)
    with pytest.raises(ValueError, match="curve 0, point 2: coordinate x is NaN"):  # the CLI's words
        vkinterp.CubicSpline([0, 1, 2, 3], [0, 1, np.nan, 2], device=DEVICE)([0.5])
    with pytest.raises(ValueError, match="device 'gpu:x' is not one of"):
        vkinterp.CubicSpline([0, 1, 2, 3], np.zeros(4), device="gpu:x")([0.5])


def test_ctrl_c_raises_keyboard_interrupt():
    # SIGINT a third of a second into a call of a few seconds: the evaluation is cancelled and
    # the call raises KeyboardInterrupt. Periodic splines take the batch path, which runs the
    # seconds this needs; series on one abscissa are checked between chunks the same way, but
    # 9 M values of them take a tenth of a second.
    import signal
    import threading

    rng = np.random.default_rng(9)
    x = np.cumsum(rng.uniform(0.5, 1.5, 2000))
    y = rng.normal(size=(3000, 2000)).astype(np.float32)
    y[:, -1] = y[:, 0]
    xq = rng.uniform(x[0], x[-1], 3000)
    spline = vkinterp.CubicSpline(x, y, axis=-1, bc_type="periodic", device=DEVICE)
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            spline(xq)
    finally:
        timer.join()


def test_no_query_points_give_an_empty_result():
    x = np.arange(6.0)
    for cls in (vkinterp.CubicSpline, vkinterp.PchipInterpolator, vkinterp.Akima1DInterpolator):
        got = cls(x, np.ones((6, 3)), device=DEVICE)(np.array([]))
        assert got.shape == (0, 3) == si.CubicSpline(x, np.ones((6, 3)))(np.array([])).shape
    c = vkinterp.CatmullRom(np.zeros((5, 2)), device=DEVICE)
    assert c(np.array([])).shape == (0, 2)
    with pytest.raises(ValueError, match="at least 1"):
        c.resample(0)


@pytest.mark.skipif(DEVICE == "cpu", reason="compares the device with the CPU reference")
@pytest.mark.parametrize("bc", BC_CASES)
def test_the_device_equals_the_cpu_bit_for_bit(bc):
    rng, x, y = series(8)
    bc_type = bc_of(bc, rng)
    q = queries(rng, x, beyond=True)
    for nu in range(3):
        a = vkinterp.CubicSpline(x, y, bc_type=bc_type, device="cpu")(q, nu)
        b = vkinterp.CubicSpline(x, y, bc_type=bc_type, device=DEVICE)(q, nu)
        assert np.array_equal(a, b), (bc, nu, np.abs(a - b).max())
