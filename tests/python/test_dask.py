"""Past one machine: a Dask y (chunked along the series), or Dask points of parametric curves,
evaluated block by block by the workers of a distributed.LocalCluster of 2 processes on this
machine's loopback, each with its own engine, equals the in-memory evaluation bit for bit."""

import os

import dask.array as da
import numpy as np
from distributed import Client, LocalCluster

import vkinterp

DEVICE = os.environ.get("VKINTERP_TEST_DEVICE", "cpu")


def test_a_dask_array_is_evaluated_by_the_workers():
    rng = np.random.default_rng(11)
    x = np.concatenate([[0.0], np.cumsum(rng.uniform(0.1, 2.0, 199))])
    y = rng.normal(size=(24, 200)).cumsum(axis=1)
    dydx = rng.normal(size=y.shape)
    xq = rng.uniform(x[0] - 5, x[-1] + 5, (30, 4))
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        lazy_y = da.from_array(y, chunks=(6, 200))
        cases = [
            (vkinterp.CubicSpline, (x, lazy_y), (x, y), {"axis": 1, "bc_type": "natural"}),
            (vkinterp.PchipInterpolator, (x, lazy_y.T), (x, y.T), {}),
            (vkinterp.Akima1DInterpolator, (x, lazy_y), (x, y), {"axis": -1, "method": "makima"}),
            (vkinterp.CubicHermiteSpline, (x, lazy_y, da.from_array(dydx, chunks=(12, 200))), (x, y, dydx),
             {"axis": 1}),
        ]
        for cls, lazy_args, args, kwargs in cases:
            lazy = cls(*lazy_args, device=DEVICE, **kwargs)
            result = lazy(xq, nu=1)
            assert isinstance(result, da.Array), cls.__name__
            got = result.compute()
            want = cls(*args, device=DEVICE, **kwargs)(xq, nu=1)
            assert got.shape == want.shape and got.dtype == np.float32, cls.__name__
            assert np.array_equal(got, want, equal_nan=True), cls.__name__
        # Parametric curves: a Dask array of points (6, 2, n, 3), in blocks of curves.
        points = rng.normal(size=(6, 2, 12, 3)).cumsum(axis=2)
        lazy_points = da.from_array(points, chunks=(2, 1, 12, 3))
        s = rng.uniform(0, 11, (5, 3))
        for cls, kwargs in [(vkinterp.CatmullRom, {"alpha": 0.5}), (vkinterp.BSpline, {"closed": True}),
                            (vkinterp.NaturalSpline, {}), (vkinterp.KochanekBartels, {"tension": 0.3})]:
            lazy, eager = cls(lazy_points, device=DEVICE, **kwargs), cls(points, device=DEVICE, **kwargs)
            for got, want in [(lazy(s, nu=1), eager(s, nu=1)), (lazy.sample(4), eager.sample(4)),
                              (lazy.resample(9), eager.resample(9)), (lazy.arc_length(), eager.arc_length())]:
                assert isinstance(got, da.Array), cls.__name__
                got = got.compute()
                assert got.shape == want.shape and got.dtype == want.dtype, cls.__name__
                assert np.array_equal(got, want), cls.__name__
        # Each worker evaluated blocks with an engine of its own.
        made = client.run(lambda: vkinterp._vkinterp.engines())
        assert len(made) == 2 and all(any(e.startswith(DEVICE) for e in v) for v in made.values()), made
        if DEVICE != "cpu":  # and the validation layer said nothing there
            said = client.run(lambda: vkinterp._vkinterp.validation_messages(DEVICE))
            assert all(m == [] for m in said.values()), said
