"""vkinterp for numpy: scipy.interpolate-shaped classes on vkinterp's engines.

Each class takes batches of series sharing one abscissa (``y`` of any shape, the points along
``axis``) and evaluates them on a Vulkan device (lavapipe, or a GPU) or on the CPU reference,
chosen by ``device``: ``"auto"`` (a Vulkan device where there is one, else the CPU reference),
``"cpu"``, ``"gpu"`` or ``"gpu:N"``. Engines are created once per process and device.

Results are float32: the kernels compute in float32 (the error budgets are in vkinterp's
docs/PRECISION.md). ``y`` is read as float32 without a copy where it is already C-contiguous
float32 with the points along the last axis; otherwise it is converted once, at construction.
Bad input raises ValueError with the message the command line gives; Ctrl-C during an
evaluation raises KeyboardInterrupt.

Classes: CubicSpline, PchipInterpolator, Akima1DInterpolator, CubicHermiteSpline (SciPy's
names, arguments and defaults), Monotone (Steffen's, on abscissae like them), and the parametric
curves SciPy lacks, CatmullRom and KochanekBartels (arc length, equal-arc-length resampling);
gradient() and upscale() give colour images as numpy arrays. Given a Dask array for ``y`` (chunked along the series, not the
points), they return a Dask array evaluated block by block on the workers, each worker with
its own engine. See docs/PYTHON.md.
"""

import numpy as np

from . import _vkinterp

__all__ = ["CubicSpline", "PchipInterpolator", "Akima1DInterpolator", "CubicHermiteSpline", "Monotone", "CatmullRom",
           "KochanekBartels", "BSpline", "NaturalSpline", "surface", "gradient", "upscale",
           "device_name"]


def device_name(device="auto"):
    """The name of the engine `device` selects (the GPU's, or the CPU reference)."""
    return _vkinterp.device_name(device)


def _is_dask(a):
    return type(a).__module__.split(".")[0] == "dask" and hasattr(a, "chunks")


def _evaluate_block(*blocks, cls, x, axis, kwargs, xq, nu, extrapolate):
    """One block of a Dask array's series, on this worker's engine."""
    s = cls(x, *blocks, axis=axis, **kwargs)
    s._nu = nu
    return s(xq, 0, extrapolate)


def _curves_block(block, cls, init, method, args):
    """One block of a Dask array's curves, on this worker's engine."""
    c = object.__new__(cls)
    _Curves.__init__(c, block, **init)
    out = getattr(c, method)(*args)
    if method == "arc_length":
        return np.stack(out, axis=-1)
    return out


def _abscissae(x, n_axis):
    x = np.asarray(x, dtype=np.float64)
    if x.ndim != 1:
        raise ValueError(f"x must be 1-D, got shape {x.shape}")
    if x.shape[0] < 2:
        raise ValueError(f"x has {x.shape[0]} point(s): at least 2 are needed")
    if x.shape[0] != n_axis:
        raise ValueError(f"x has {x.shape[0]} points but y has {n_axis} along axis")
    if not np.all(np.isfinite(x)):
        raise ValueError(f"x[{int(np.flatnonzero(~np.isfinite(x))[0])}] is not finite")
    steps = np.diff(x)
    if np.any(steps <= 0):
        i = int(np.flatnonzero(steps <= 0)[0]) + 1
        raise ValueError(f"x must be strictly increasing: x[{i}] = {x[i]!r} follows x[{i - 1}] = {x[i - 1]!r}")
    return x


class _Series:
    """The shared part: y moved so that its points are along the last axis, as (series, n)."""

    _family = None
    _lazy = None
    # _prepare()'s state, {"prepared": None until the second call, False where the series cannot
    # be, "called": whether a first call was made}, shared with the derivative() objects.
    _shared = None

    def _defer(self, x, y, axis, kwargs, dydx=None):
        """Keeps a Dask y (and dydx) for evaluation block by block on its workers: each block a
        run of whole series (the points' axis in one chunk)."""
        if not -y.ndim <= axis < y.ndim:
            raise ValueError(f"axis {axis} is out of bounds for y of {y.ndim} dimensions")
        self.axis = axis % y.ndim
        self.x = _abscissae(x, y.shape[self.axis])
        y = y.rechunk({self.axis: -1})
        if dydx is not None:
            if tuple(dydx.shape) != tuple(y.shape):
                raise ValueError(f"dydx has shape {dydx.shape}, y {y.shape}: they must be the same")
            import dask.array as da

            dydx = (dydx if _is_dask(dydx) else da.from_array(np.asarray(dydx))).rechunk(y.chunks)
        self._lazy = (y, dydx, kwargs)
        self._nu = 0
        self.device = kwargs.get("device", "auto")
        self.extrapolate = kwargs.get("extrapolate")

    def __init__(self, x, y, axis, extrapolate, device, dydx=None):
        y = np.asarray(y)
        if y.ndim == 0:
            raise ValueError("y must have at least one dimension")
        if not np.issubdtype(y.dtype, np.number) or np.iscomplexobj(y):
            raise ValueError(f"y must be real numbers, got {y.dtype}")
        self.axis = axis % y.ndim if -y.ndim <= axis < y.ndim else None
        if self.axis is None:
            raise ValueError(f"axis {axis} is out of bounds for y of {y.ndim} dimensions")
        self.x = _abscissae(x, y.shape[self.axis])
        moved = np.moveaxis(y, self.axis, -1)
        self._shape = moved.shape[:-1]  # the series' own shape
        self._y = np.ascontiguousarray(moved.reshape(-1, moved.shape[-1]), dtype=np.float32)
        self._dydx = None
        if dydx is not None:
            dydx = np.asarray(dydx)
            if dydx.shape != y.shape:
                raise ValueError(f"dydx has shape {dydx.shape}, y {y.shape}: they must be the same")
            d = np.moveaxis(dydx, self.axis, -1)
            self._dydx = np.ascontiguousarray(d.reshape(-1, d.shape[-1]), dtype=np.float32)
        self.extrapolate = extrapolate
        self.device = device
        self._nu = 0  # derivative() objects evaluate a derivative of the original
        self._bc = ""
        self._bc_last = ""
        self._slopes = None
        self._second = None

    def _extrapolation(self, extrapolate):
        if extrapolate is None:
            extrapolate = self.extrapolate
        if extrapolate == "periodic":
            return "periodic", False
        return ("cubic" if extrapolate else "clamp"), not extrapolate

    def __call__(self, x, nu=0, extrapolate=None):
        """The interpolant (or its nu-th derivative, nu 0 to 2) at x; float32, shaped as
        y.shape with the axis replaced by x.shape. Outside [x[0], x[-1]] without extrapolation:
        NaN."""
        nu = int(nu) + self._nu
        if nu < 0 or nu > 2:
            raise ValueError(f"nu = {nu}: vkinterp gives the value and the first two derivatives")
        xq = np.asarray(x, dtype=np.float64)
        flat = np.ascontiguousarray(xq.ravel())
        if self._lazy is not None:
            return self._call_blocks(xq, flat, nu, extrapolate)
        if not np.all(np.isfinite(flat)):
            i = int(np.flatnonzero(~np.isfinite(flat))[0])
            raise ValueError(f"x[{i}] = {flat[i]!r}: query points must be finite")
        mode, nan_outside = self._extrapolation(extrapolate)
        prepared = self._prepare()
        if prepared is not None:
            out = _vkinterp.evaluate_prepared(prepared, flat, nu=nu, extrapolate=mode, device=self.device)
        else:
            out = _vkinterp.evaluate(self._family, self._abscissae(), self._y, flat, nu=nu, bc=self._bc,
                                     bc_last=self._bc_last, end_slopes=self._slopes, end_second=self._second,
                                     dydx=self._dydx, extrapolate=mode, device=self.device)
        if nan_outside:
            out[:, (flat < self.x[0]) | (flat > self.x[-1])] = np.nan
        out = out.reshape(self._shape + xq.shape)
        k = len(self._shape)
        return np.moveaxis(out, list(range(k, k + xq.ndim)), list(range(self.axis, self.axis + xq.ndim)))

    def _prepare(self):
        """The series prepared at the second call, as SciPy's classes are at construction: the
        values copied, the slopes (a natural spline's solved) made once for every later call of
        this object and of its derivative() objects, which share it. None at the first call,
        which evaluates at once (an object called once, the common case, costs no copy), and
        where the series cannot be prepared (periodic)."""
        state = self._state()
        if state["prepared"] is None:
            if not state["called"]:
                state["called"] = True
            elif self._y.size:
                p = _vkinterp.prepare(self._family, self._abscissae(), self._y, bc=self._bc,
                                      bc_last=self._bc_last, end_slopes=self._slopes, end_second=self._second,
                                      dydx=self._dydx, device=self.device)
                state["prepared"] = False if p is None else p
        return state["prepared"] or None

    def _state(self):
        if self._shared is None:
            self._shared = {"prepared": None, "called": False}
        return self._shared

    @property
    def _prepared(self):
        return self._shared["prepared"] if self._shared else None

    def __getstate__(self):
        """Pickled (multiprocessing, Dask) without its preparation, which a copy makes again."""
        state = self.__dict__.copy()
        state.pop("_shared", None)
        return state

    def _call_blocks(self, xq, flat, nu, extrapolate):
        """A Dask array: each block of series evaluated where it lies (dask.array.map_blocks)."""
        import dask.array as da

        y, dydx, kwargs = self._lazy
        a = self.axis
        chunks = tuple((flat.size,) if i == a else c for i, c in enumerate(y.chunks))
        arrays = [y] if dydx is None else [y, dydx]
        out = da.map_blocks(_evaluate_block, *arrays, dtype=np.float32, chunks=chunks, cls=type(self), x=self.x,
                            axis=a, kwargs=kwargs, xq=flat, nu=nu, extrapolate=extrapolate)
        if xq.ndim != 1:
            out = out.reshape(tuple(y.shape[:a]) + xq.shape + tuple(y.shape[a + 1:]))
        return out

    def _abscissae(self):
        return self.x

    def derivative(self, nu=1):
        """An interpolant of the same class evaluating the nu-th derivative (up to the second)."""
        if nu < 0 or self._nu + nu > 2:
            raise ValueError(f"derivative of order {self._nu + nu}: vkinterp gives up to the second")
        if self._lazy is None:
            self._state()  # one preparation for this object and its derivatives
        d = object.__new__(type(self))
        d.__dict__.update(self.__dict__)
        d._nu = self._nu + nu
        return d


def _bc_side(side, which):
    """One end's condition in SciPy's forms: a name, or (order, value)."""
    if isinstance(side, str):
        return side, None
    try:
        order, value = side
    except (TypeError, ValueError):
        raise ValueError(f"bc_type's {which} end {side!r} is not a name or (order, value)") from None
    return int(order), value


class CubicSpline(_Series):
    """scipy.interpolate.CubicSpline on vkinterp: C2 cubic splines through each series.

    bc_type: "not-a-knot" (default), "natural", "clamped", "periodic" (y[0] == y[-1] along axis;
    extrapolation then periodic), or a pair (first end, last end) of those names (not periodic)
    or of (1, first derivative) / (2, second derivative), each value a number or one per
    series. extrapolate: True (default; the end polynomials continued), False (NaN outside), or
    "periodic".
    """

    _family = "natural"

    def __init__(self, x, y, axis=0, bc_type="not-a-knot", extrapolate=None, device="auto"):
        if _is_dask(y):
            if not isinstance(bc_type, str) and any(np.ndim(side[1]) > 0 for side in bc_type if
                                                    not isinstance(side, str)):
                raise ValueError("per-series end values with a Dask y: give one value for every series")
            return self._defer(x, y, axis, dict(bc_type=bc_type, extrapolate=extrapolate, device=device))
        periodic = bc_type == "periodic"
        if extrapolate is None:
            extrapolate = "periodic" if periodic else True
        super().__init__(x, y, axis, extrapolate, device)
        names = ("not-a-knot", "natural", "clamped")
        if isinstance(bc_type, str):
            if bc_type not in names + ("periodic",):
                raise ValueError(f"bc_type '{bc_type}' is not not-a-knot, natural, clamped, periodic or "
                                 f"((order, value), (order, value))")
            sides = [(bc_type, 0.0), (bc_type, 0.0)]
        else:
            try:
                pair = [_bc_side(side, which) for side, which in zip(bc_type, ("first", "last"), strict=True)]
            except ValueError as e:
                raise ValueError(f"bc_type {bc_type!r}: {e}" if "end" in str(e) else
                                 f"bc_type {bc_type!r} is not a name or a pair of end conditions") from None
            sides = []
            for (kind, value), which in zip(pair, ("first", "last")):
                if kind == 1:
                    sides.append(("clamped", value))
                elif kind == 2:
                    sides.append(("natural", value))
                elif kind in names:
                    sides.append((kind, 0.0))
                else:
                    raise ValueError(f"bc_type's {which} end {kind!r}: not-a-knot, natural, clamped, (1, slope) or "
                                     f"(2, second derivative)")
        self._bc, self._bc_last = sides[0][0], sides[1][0]

        def per_series(kind):
            v = [np.broadcast_to(np.asarray(value if k == kind else 0.0, dtype=np.float32), self._shape).reshape(-1)
                 for k, value in sides]
            return np.ascontiguousarray(np.stack(v, axis=1), dtype=np.float32)

        if "clamped" in (self._bc, self._bc_last):
            self._slopes = per_series("clamped")
        if any(k == "natural" and np.any(np.asarray(v) != 0) for k, v in sides):
            self._second = per_series("natural")
        if periodic:
            first, last = self._y[:, 0], self._y[:, -1]
            if not np.array_equal(first, last):
                i = int(np.flatnonzero(first != last)[0])
                raise ValueError(f"bc_type periodic: series {i} ends at {last[i]!r}, not at its first value "
                                 f"{first[i]!r}")
            self._y = np.ascontiguousarray(self._y[:, :-1])

    def _abscissae(self):
        return self.x


class PchipInterpolator(_Series):
    """scipy.interpolate.PchipInterpolator on vkinterp: Fritsch-Carlson monotone cubics."""

    _family = "pchip"

    def __init__(self, x, y, axis=0, extrapolate=None, device="auto"):
        if _is_dask(y):
            return self._defer(x, y, axis, dict(extrapolate=extrapolate, device=device))
        super().__init__(x, y, axis, True if extrapolate is None else extrapolate, device)


class Akima1DInterpolator(_Series):
    """scipy.interpolate.Akima1DInterpolator on vkinterp; method "akima" (default) or "makima"
    (modified Akima). No extrapolation by default (NaN outside, as SciPy)."""

    def __init__(self, x, y, axis=0, method="akima", extrapolate=None, device="auto"):
        if method not in ("akima", "makima"):
            raise ValueError(f"method '{method}' is not akima or makima")
        self._family = method
        if _is_dask(y):
            return self._defer(x, y, axis, dict(method=method, extrapolate=extrapolate, device=device))
        super().__init__(x, y, axis, False if extrapolate is None else extrapolate, device)


class CubicHermiteSpline(_Series):
    """scipy.interpolate.CubicHermiteSpline on vkinterp: cubics with the given slopes dydx."""

    _family = "hermite"

    def __init__(self, x, y, dydx, axis=0, extrapolate=None, device="auto"):
        if _is_dask(y):
            return self._defer(x, y, axis, dict(extrapolate=extrapolate, device=device), dydx=dydx)
        super().__init__(x, y, axis, True if extrapolate is None else extrapolate, device, dydx=dydx)


class Monotone(_Series):
    """Steffen's monotone cubic (1990) through each series, shaped like PchipInterpolator: it
    never overshoots the data between two points."""

    _family = "monotone"

    def __init__(self, x, y, axis=0, extrapolate=None, device="auto"):
        if _is_dask(y):
            return self._defer(x, y, axis, dict(extrapolate=extrapolate, device=device))
        super().__init__(x, y, axis, True if extrapolate is None else extrapolate, device)


class _Curves:
    """Parametric curves through points (..., n, k), k 1 to 4 components, in the global
    parameter s = segment + u in [0, segments] (a closed curve has n segments, an open one
    n - 1). Results are float32 (..., rows, k)."""

    _family = None

    _lazy = None

    def __init__(self, points, closed, device, tension=0.5, exponent=0.0, tcb=None, end=""):
        p = points if _is_dask(points) else np.asarray(points)
        if p.ndim < 2 or not 1 <= p.shape[-1] <= 4:
            raise ValueError(f"points must be (..., n, k) with 1 to 4 components, got shape {p.shape}")
        self.closed = bool(closed)
        self.device = device
        self._n, self._k = p.shape[-2], p.shape[-1]
        if _is_dask(p):
            # Evaluated block by block on the workers, each block whole curves.
            self._shape = tuple(p.shape[:-2])
            self._lazy = p.rechunk({p.ndim - 2: -1, p.ndim - 1: -1})
            self._init = dict(closed=closed, device=device, tension=tension, exponent=exponent, tcb=tcb, end=end)
            return
        self._shape = p.shape[:-2]
        self._points = np.ascontiguousarray(p.reshape((-1,) + p.shape[-2:]), dtype=np.float32)
        self._tcb = None if tcb is None else np.ascontiguousarray(
            np.broadcast_to(np.asarray(tcb, dtype=np.float32), p.shape[:-1] + (3,)).reshape(
                self._points.shape[:2] + (3,)))
        self._params = dict(closed=self.closed, tension=float(tension), exponent=float(exponent), tcb=self._tcb,
                            end=end, end_tangents=None)

    @property
    def segments(self):
        return self._n if self.closed else self._n - 1

    def _blocks(self, method, args, rows):
        """A Dask array of method(*args) over the blocks of curves: rows (m, k) a curve, or
        rows None for the arc lengths (with their error bounds, stacked last)."""
        import dask.array as da

        p = self._lazy
        batch = p.chunks[:-2]
        tail = ((2,),) if rows is None else ((rows,), (self._k,))
        return da.map_blocks(_curves_block, p, dtype=np.float64 if rows is None else np.float32,
                             chunks=batch + tail, drop_axis=[p.ndim - 1] if rows is None else [],
                             cls=type(self), init=self._init, method=method, args=args)

    def _run(self, nu, **sampling):
        if not 0 <= nu <= 2:
            raise ValueError(f"nu = {nu}: vkinterp gives the value and the first two derivatives")
        out = _vkinterp.evaluate_curves(self._family, self._points, nu=int(nu), device=self.device, **self._params,
                                        **sampling)
        return out.reshape(self._shape + out.shape[1:])

    def __call__(self, s, nu=0):
        """The curves (or their nu-th derivative in s) at global parameters s: (..., s.shape, k)."""
        s = np.asarray(s, dtype=np.float64)
        if self._lazy is not None:
            flat = np.ascontiguousarray(s.ravel())
            out = self._blocks("__call__", (flat, nu), flat.size)
            return out.reshape(self._shape + s.shape + (self._k,))
        if s.size == 0:
            return np.zeros(self._shape + s.shape + self._points.shape[-1:], dtype=np.float32)
        out = self._run(nu, at=np.ascontiguousarray(s.ravel()))
        return out.reshape(self._shape + s.shape + out.shape[-1:])

    def sample(self, samples_per_segment=16, nu=0):
        """samples_per_segment samples a segment and the end: (..., segments * S + 1, k)."""
        if int(samples_per_segment) < 1:
            raise ValueError(f"sample: {samples_per_segment} samples a segment; at least 1")
        if self._lazy is not None:
            return self._blocks("sample", (samples_per_segment, nu), self.segments * int(samples_per_segment) + 1)
        return self._run(nu, samples_per_segment=int(samples_per_segment))

    def resample(self, count, nu=0):
        """count samples equally spaced along each curve's arc length: (..., count, k)."""
        if int(count) < 1:
            raise ValueError(f"resample: {count} samples; at least 1")
        if self._lazy is not None:
            return self._blocks("resample", (count, nu), int(count))
        return self._run(nu, arc_length_samples=int(count))

    def arc_length(self, error_bound=False):
        """Each curve's length (float64, shaped as the batch); with error_bound, also a bound on
        its error."""
        if self._lazy is not None:
            both = self._blocks("arc_length", (True,), None)
            return (both[..., 0], both[..., 1]) if error_bound else both[..., 0]
        lengths, bounds = _vkinterp.arc_lengths(self._family, self._points, device=self.device, **self._params)
        lengths = np.asarray(lengths).reshape(self._shape)
        return (lengths, np.asarray(bounds).reshape(self._shape)) if error_bound else lengths


    def frames(self, samples_per_segment=16, s=None, count=None, type="rmf", up=None, close_loops=False,
               twist=0.0):
        """A frame per sample of 2- or 3-component curves (docs/FRAMES.md): samples_per_segment
        a segment, or at global parameters s, or count equally along the arc. type "rmf"
        (rotation-minimizing, double reflection; its first normal from up, default +z) or
        "frenet"; close_loops turns a closed curve's frames so that the last meets the first;
        twist radians turn them about the tangent along each curve. A dict of float32 arrays
        shaped as the batch: "position", "tangent", "normal", "binormal" (..., rows, 3),
        "quaternion" (..., rows, 4: x, y, z, w, rotating x, y, z onto tangent, normal,
        binormal), "curvature" and "torsion" (..., rows)."""
        if self._lazy is not None:
            raise ValueError("frames take curves in memory; compute the Dask array's blocks first")
        if up is not None and not any(float(v) for v in up):
            raise ValueError(f"up {tuple(up)}: give a direction, not all 0 (None for +z)")
        sampling = {}
        if s is not None:
            sampling["at"] = np.ascontiguousarray(np.asarray(s, dtype=np.float64).ravel())
        elif count is not None:
            if int(count) < 1:
                raise ValueError(f"frames: {count} samples; at least 1")
            sampling["arc_length_samples"] = int(count)
        else:
            if int(samples_per_segment) < 1:
                raise ValueError(f"frames: {samples_per_segment} samples a segment; at least 1")
            sampling["samples_per_segment"] = int(samples_per_segment)
        out = _vkinterp.frames(self._family, self._points, device=self.device, type=type,
                               up=None if up is None else [float(v) for v in up], close_loops=bool(close_loops),
                               twist=float(twist), **self._params, **sampling)
        return {name: a.reshape(self._shape + a.shape[1:]) for name, a in out.items()}

    def replan(self, at, points, duration_ratio=1.0):
        """Changes the ongoing motion at s = at (Ogniewski's obstacle example): a curve of the same
        family that starts at this one's point there with its velocity times duration_ratio (C1)
        and passes through `points` (m, k), its s = 0 at the switch. One curve only."""
        if self._shape != () or self._lazy is not None:
            raise ValueError(f"replan takes one curve in memory; this object holds {self._shape} of them")
        new = np.ascontiguousarray(np.asarray(points, dtype=np.float32))
        p, t = _vkinterp.replan(self._family, self._points, at=float(at), new_points=new,
                                duration_ratio=float(duration_ratio), device=self.device, **self._params)
        out = object.__new__(type(self))
        out.__dict__.update(self.__dict__)
        out._points = np.ascontiguousarray(p[None])
        out._n = p.shape[0]
        out.closed = False
        out._tcb = None if self._tcb is None else np.zeros((1, p.shape[0], 3), dtype=np.float32)
        out._params = dict(self._params, closed=False, tcb=out._tcb, end="tangents",
                           end_tangents=np.ascontiguousarray(t[None]))
        return out


class CatmullRom(_Curves):
    """Cardinal / Catmull-Rom splines through points (..., n, k): alpha the knot exponent (0
    uniform, 0.5 centripetal, 1 chordal; Yuksel et al.), tension the lecture's a (0.5 is
    Catmull-Rom); open curves end by reflection, or end="duplicate"."""

    _family = "cardinal"

    def __init__(self, points, alpha=0.5, tension=0.5, closed=False, end="", device="auto"):
        super().__init__(points, closed, device, tension=tension, exponent=alpha, end=end)


class BSpline(_Curves):
    """Uniform cubic B-splines with points (..., n, k) as their control points: C2, approximating
    (scipy.interpolate.BSpline with integer knots over the points and ghost points at the ends).
    Open curves add reflected ghost points (2 P[0] - P[1] before, 2 P[n-1] - P[n-2] after: the
    curve starts and ends at the end points), or repeat the end points with end="duplicate";
    closed ones wrap around. s in [0, n - 1] (open) or [0, n] (closed)."""

    _family = "bspline"

    def __init__(self, points, closed=False, end="", device="auto"):
        super().__init__(points, closed, device, end=end)


class NaturalSpline(_Curves):
    """Interpolating C2 cubic splines through points (..., n, k) at s = 0, 1, ..., n - 1, what
    scipy.interpolate.CubicSpline(arange(n), points, axis=-2, bc_type=end) gives: end="natural"
    (zero second derivative at both ends, the default) or "not-a-knot"; closed curves are
    periodic (bc_type="periodic" through the points and the first again). One tridiagonal solve
    a curve, on the device."""

    _family = "natural"

    def __init__(self, points, closed=False, end="natural", device="auto"):
        if end not in ("natural", "not-a-knot"):
            raise ValueError(f"end '{end}': NaturalSpline takes 'natural' or 'not-a-knot'")
        super().__init__(points, closed, device, end="" if closed else end)


class KochanekBartels(_Curves):
    """Kochanek-Bartels splines: tension, continuity and bias, one value or one per point."""

    _family = "kochanek-bartels"

    def __init__(self, points, tension=0.0, continuity=0.0, bias=0.0, closed=False, device="auto"):
        if _is_dask(points):
            if any(np.ndim(v) for v in (tension, continuity, bias)):
                raise ValueError("KochanekBartels of a Dask array takes one tension, continuity and bias for all")
            tcb = np.array([tension, continuity, bias], dtype=np.float32)
            super().__init__(points, closed, device, tcb=tcb)
            return
        p = np.asarray(points)
        tcb = np.stack(np.broadcast_arrays(*(np.asarray(v, dtype=np.float32) for v in (tension, continuity, bias))),
                       axis=-1)
        if tcb.ndim > 1 and tcb.shape[:-1] != p.shape[:-1][-tcb.ndim + 1:]:
            tcb = np.broadcast_to(tcb, p.shape[:-1] + (3,))
        super().__init__(points, closed, device, tcb=tcb)


def surface(grid, type="bspline", samples=8, samples_u=None, samples_v=None, closed_u=False, closed_v=False,
            end_u=None, end_v=None, tension=0.5, exponent=0.0, exponent_u=None, exponent_v=None, du=None, dv=None,
            duv=None, at_uv=None, derivatives=0, normals=False, device="auto"):
    """A tensor-product bicubic surface over grid (rows, cols, components), float32 (docs/SURFACES.md).

    type: bspline (approximating, C2), cardinal (tension; exponent per direction: 0 uniform, 0.5
    centripetal, 1 chordal), bezier (4 x 4 nets sharing their edges), hermite (du, dv and
    optionally duv, each of the grid's shape) or natural (C2). u runs along a row, v down a column;
    each direction open (end_u, end_v: reflect or duplicate; natural) or closed. Returns a dict of
    float32 arrays: "position" of shape (pv * samples_v + 1, pu * samples_u + 1, components) on the
    sample grid, or (pairs, components) at at_uv, an array of (u, v) global parameters; with
    derivatives 1 also "su" and "sv", with 2 also "suu", "suv" and "svv"; with normals=True
    "normal", unit, 3 components."""
    grid = np.ascontiguousarray(grid, dtype=np.float32)
    if grid.ndim != 3:
        raise ValueError("surface: the grid must be (rows, cols, components)")
    fields = {}
    for name, value in (("du", du), ("dv", dv), ("duv", duv)):
        if value is not None:
            fields[name] = np.ascontiguousarray(value, dtype=np.float32)
    if at_uv is not None:
        at_uv = np.ascontiguousarray(at_uv, dtype=np.float64).reshape(-1, 2)
    return _vkinterp.surface(
        grid, type=type, samples_u=int(samples if samples_u is None else samples_u),
        samples_v=int(samples if samples_v is None else samples_v), closed_u=bool(closed_u),
        closed_v=bool(closed_v), end_u=end_u or "", end_v=end_v or "", tension=float(tension),
        exponent_u=float(exponent if exponent_u is None else exponent_u),
        exponent_v=float(exponent if exponent_v is None else exponent_v), at_uv=at_uv,
        derivatives=int(derivatives), normals=bool(normals), device=device, **fields)


def gradient(stops=None, width=256, height=1, method=None, space=None, hue=None, gamut="clip", css=None,
             bits=8, raw=False, device="auto"):
    """A colour gradient as (height, width, 4) uint8 (bits=8) or uint16 (bits=16) sRGB pixels,
    straight alpha; raw=True: the float32 colours before clipping. stops as the command line's
    --stops ("red, #00f 30%, oklch(70% 0.1 200)"), or css a whole CSS gradient
    ("linear-gradient(to right in oklch, red, blue)", method linear unless given; its own space
    and hue). space: oklab (default) or any CSS Color 4 interpolation space; hue: shorter
    (default), longer, increasing or decreasing, for the polar ones. Methods: artifact-free
    (default), linear, cubic, trigonometric, smoothstep, cosine, monotone,
    artifact-free-direction."""
    if (stops is None) == (css is None):
        raise ValueError("gradient takes stops or css")
    if css is not None and (space is not None or hue is not None):
        raise ValueError("gradient: a CSS gradient gives its own space and hue (write them in it: 'in oklch longer hue')")
    return _vkinterp.gradient(stops=stops or "", css=css or "", width=int(width), height=int(height),
                              method=method or ("" if css else "artifact-free"), space=space or "oklab",
                              hue=hue or "shorter", gamut=gamut, bits=int(bits), raw=bool(raw), device=device)


def upscale(pixels, scale=2.0, scale_y=None, method="artifact-free", space="srgb-linear", gamut="clip", raw=False,
            device="auto"):
    """An RGB or RGBA image (h, w, 3 or 4) uint8 or uint16, sRGB-encoded, enlarged by scale (and
    scale_y down the columns): RGBA (H, W, 4) of the same type (RGB opaque), or float32 with
    raw=True. Methods: artifact-free (default), cubic, linear, nearest."""
    p = np.asarray(pixels)
    if p.ndim == 3 and p.shape[2] == 3:  # RGB: opaque
        top = np.iinfo(p.dtype).max if np.issubdtype(p.dtype, np.integer) else 1
        p = np.concatenate([p, np.full(p.shape[:2] + (1,), top, dtype=p.dtype)], axis=2)
    return _vkinterp.upscale(np.ascontiguousarray(p), scale=float(scale), scale_y=float(scale_y or 0.0),
                             method=method, space=space, gamut=gamut, raw=bool(raw), device=device)
