#!/usr/bin/python3
"""Independent oracle: vkinterp's abscissa families against SciPy / numpy in float64.

    /usr/bin/python3 tests/scipy/scipy_agreement.py build/default/vkinterp [--gpu] [--seed N]
                                                    [--only SUBSTRING] [--keep DIR] [--mutate NAME]

(Debian 12: apt-get install python3-numpy python3-scipy; numpy 1.24, SciPy 1.10.1. Use the
system interpreter, /usr/bin/python3, where another python3 without numpy comes first on PATH.)

For every case it writes a seeded random batch of series on uneven abscissae as .npy files and
a job file into a temporary folder, runs

    vkinterp --device cpu eval --job JOB --out OUT.npy --dense --derivatives 2

(and with --gpu the same with --device auto, under the validation layer, for the first two
cases of each family and every closed one; --gpu-all for all of them), loads OUT.npy, OUT.d1.npy, OUT.d2.npy
and compares value, d/dx and d2/dx2 at every query against the expectation computed in
float64 by SciPy (CubicSpline, CubicHermiteSpline, PchipInterpolator, Akima1DInterpolator,
PPoly) and numpy (numpy.interp; the slopes of cardinal, monotone and makima, which SciPy 1.10
lacks, written from their published definitions, then handed to CubicHermiteSpline). No
expected number comes from vkinterp.

It prints one line per case and device with the largest error / budget of the value, d1 and d2,
and exits 0 when every comparison is within budget; otherwise it prints each failing comparison
(family, options, curve, query index, component, expected, got, error, budget) and exits 1.
--mutate NAME replaces one expectation by a plausible wrong one (see MUTATIONS) to show that the
budgets are tight enough to catch it: every mutation must make the script fail.
--unit-budgets sets every budget constant to 1 (calibration: the ratios are then error / unit).
"""

import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.interpolate import (Akima1DInterpolator, CubicHermiteSpline, CubicSpline,
                               PchipInterpolator, PPoly)

EPS32 = float(np.finfo(np.float32).eps)  # 2^-23, the spacing of float32 at 1

# ---------------------------------------------------------------------------------------------
# Error budgets.
#
# vkinterp evaluates in float32 data that is exact in float64. Per curve let
#   Y  = max |y| of the points,          S  = max |dy/dx| (knot slopes and chord slopes),
#   D2 = max |d2y/dx2| over the pieces' ends, D3 = max |d3y/dx3| (6 * leading coefficient),
#   hmin, hmax = the smallest and largest knot spacing, h_e = the spacing of the end piece,
#   X  = max |x| over the knots and the queries: float32 rounding of x moves a knot or a
#        query by up to X * eps32 / 2, which moves a value by S times that, a chord slope by
#        S * X * eps / h, a second derivative by S * X * eps / h^2 and by D3 * X * eps;
#   d1(q), d2(q) = the expected derivatives at the query.
# Rounding the points to float32 and evaluating a cubic in float32 costs a few eps of
# (Y + S h) in value, a slope computed from chords eps * Y / h, a second derivative
# eps * Y / h^2 (and eps of D2 itself). So, at a query inside [x0, x_end] (or wrapped
# periodically into it), in units of eps32:
#   value  (Y + S hmax)             + X max(S, |d1(q)|)
#   d1     (S + Y / hmin)           + X (S / hmin + max(D2, |d2(q)|))
#   d2     (D2 + S/hmin + Y/hmin^2) + X (S / hmin^2 + D3)
# Beyond the ends the end piece p(u) = sum a_m u^m, u = (q - x_piece) / h_e, is continued.
# Its coefficients carry errors of about E = Y + S hmax + X S (arithmetic and the rounded
# knots) each, and the rounded knots move u by u X eps / h_e, so for "cubic" add
#   value  E ((1 + u)^3 - 1)        + X |d1(q)| u
#   d1     3 E (1 + u)^2 / h_e      + X (|d2(q)| u + |d1(q)| / h_e)
#   d2     6 E (1 + u) / h_e^2      + X (D3 u + 2 |d2(q)| / h_e)
# (u now the distance beyond the end in units of h_e, 0 inside) and for "linear" add
# (Y + S hmax + X S) u to the value (the end slope's error times the distance); "clamp" adds
# nothing. The budget is C * that * eps32 with C from C_INSIDE or C_BEYOND (value, d1, d2).
# Calibration (--unit-budgets, seeds 1..20, CPU device, all cases): the largest
# error / unit budget was inside 1.55 (closed natural, n = 3; 0.86 for every other family),
# 1.05 (d1), 3.72 (d2, not-a-knot n <= 6); beyond 0.93, 0.95, 0.88. The constants are about
# four times those.
# A derivative that jumps at a knot (d1 of linear, d2 of the C1 families, d1 and d2 of clamp /
# linear extrapolation at the ends) is accepted from either side for a query within
# KNOT_TOL_EPS * eps32 * X of that knot (an exact knot included).
C_INSIDE = (6.0, 4.0, 15.0)  # value, d1, d2 at queries in [x0, x_end] (and periodic ones)
C_BEYOND = (4.0, 4.0, 4.0)  # value, d1, d2 at queries extrapolated by cubic / linear / clamp
KNOT_TOL_EPS = 4.0

MUTATIONS = {
    "natural-for-not-a-knot": "expect bc_type='natural' where the job asks not-a-knot",
    "pchip-end-3-point": "pchip end slopes from the plain three-point formula (no Moler rule)",
    "akima-for-makima": "expect SciPy's Akima where the job asks makima",
    "makima-full-pm": "makima weights with |m[i+3] + m[i+2]| instead of half of it",
    "akima-fill-left": "Akima's undefined slopes (m1 == m2 != m3 == m4) set to the left chord",
    "cardinal-uniform": "cardinal slopes (P[i+1] - P[i-1]) / (x[i+1] - x[i-1]) (no Barry-Goldman)",
    "cardinal-duplicate-as-reflect": "cardinal 'duplicate' ends with the reflect factor 2a",
    "steffen-fritsch-carlson": "monotone slopes from SciPy's pchip instead of Steffen",
    "clamped-swap": "clamped end tangents swapped between the two ends",
    "periodic-as-natural": "closed natural curve expected as an open natural spline + wrap",
    "linear-extrap-chord": "linear extrapolation with the end chord instead of the end slope",
    "float32-x": "expectation on x rounded to float32 and scaled by 1 + 1e-4 (a small x error)",
}


# ---------------------------------------------------------------------------------------------
# Slopes SciPy 1.10 does not have, from their published definitions.

def cardinal_slopes(x, y, a, end):
    """Catmull-Rom / cardinal on knots x (Barry-Goldman), tension a; ends 'reflect' (2a * end
    chord slope) or 'duplicate' (a * end chord slope)."""
    h = np.diff(x)[:, None]
    s = np.diff(y, axis=0) / h
    t = np.empty_like(y)
    if MUTATE == "cardinal-uniform":
        t[1:-1] = 2 * a * (y[2:] - y[:-2]) / (x[2:] - x[:-2])[:, None]
    else:
        t[1:-1] = 2 * a * (s[:-1] - (y[2:] - y[:-2]) / (x[2:] - x[:-2])[:, None] + s[1:])
    f = 2 * a if end == "reflect" or MUTATE == "cardinal-duplicate-as-reflect" else a
    t[0] = f * s[0]
    t[-1] = f * s[-1]
    return t


def steffen_slopes(x, y):
    """Steffen (1990), uneven x; open ends by reflection (slope = end chord slope)."""
    if MUTATE == "steffen-fritsch-carlson":
        return PchipInterpolator(x, y).derivative()(x)
    h = np.diff(x)[:, None]
    s = np.diff(y, axis=0) / h
    p = (s[:-1] * h[1:] + s[1:] * h[:-1]) / (h[:-1] + h[1:])
    t = np.empty_like(y)
    t[1:-1] = (np.sign(s[:-1]) + np.sign(s[1:])) * np.minimum(
        np.minimum(np.abs(s[:-1]), np.abs(s[1:])), 0.5 * np.abs(p))
    t[0] = s[0]
    t[-1] = s[-1]
    return t


def extended_chords(x, y):
    """SciPy 1.10 Akima1DInterpolator's layout: the n-1 chord slopes and two linearly
    extrapolated ones on each side."""
    m = np.empty((x.size + 3,) + y.shape[1:])
    m[2:-2] = np.diff(y, axis=0) / np.diff(x)[:, None]
    m[1] = 2.0 * m[2] - m[3]
    m[0] = 2.0 * m[1] - m[2]
    m[-2] = 2.0 * m[-3] - m[-4]
    m[-1] = 2.0 * m[-2] - m[-3]
    return m


def makima_slopes(x, y):
    """Modified Akima as SciPy 1.13 Akima1DInterpolator(method='makima'), on SciPy 1.10's array
    layout: m holds the n-1 chord slopes and two linearly extrapolated ones on each side."""
    m = extended_chords(x, y)
    t = 0.5 * (m[3:] + m[:-3])
    dm = np.abs(np.diff(m, axis=0))
    pm = np.abs(m[1:] + m[:-1])
    w = 1.0 if MUTATE == "makima-full-pm" else 0.5
    f1 = dm[2:] + w * pm[2:]
    f2 = dm[:-2] + w * pm[:-2]
    f12 = f1 + f2
    ind = np.nonzero(f12 > 1e-9 * np.max(f12, initial=-np.inf))
    x_ind, y_ind = ind[0], ind[1:]
    t[ind] = (f1[ind] * m[(x_ind + 1,) + y_ind] + f2[ind] * m[(x_ind + 2,) + y_ind]) / f12[ind]
    return t


def akima_fill_left_slopes(x, y, t):
    """Mutation only: SciPy's Akima slopes t, but the left chord where they are undefined."""
    m = extended_chords(x, y)
    dm = np.abs(np.diff(m, axis=0))
    f12 = dm[2:] + dm[:-2]
    fill = ~(f12 > 1e-9 * np.max(f12))
    t = t.copy()
    t[fill] = m[1:-2][fill]
    global FILLS
    FILLS += int(np.count_nonzero(fill & (m[1:-2] != m[2:-1])))
    return t


def pchip_3point_slopes(x, y):
    """Mutation only: pchip with the naive three-point end formula."""
    d = PchipInterpolator(x, y).derivative()(x)
    h = np.diff(x)[:, None]
    s = np.diff(y, axis=0) / h
    d[0] = ((2 * h[0] + h[1]) * s[0] - h[0] * s[1]) / (h[0] + h[1])
    d[-1] = ((2 * h[-1] + h[-2]) * s[-1] - h[-1] * s[-2]) / (h[-1] + h[-2])
    return d


# ---------------------------------------------------------------------------------------------
# The expected curve of one series: a SciPy PPoly (breakpoints x, coefficients (deg+1, n-1, k)).

def build_model(case, x, y, tangents):
    fam, o = case["family"], case["opts"]
    if MUTATE == "float32-x":
        x = x.astype(np.float32).astype(np.float64) * (1 + 1e-4)
    if fam == "linear":
        s = np.diff(y, axis=0) / np.diff(x)[:, None]
        c = np.zeros((2, x.size - 1, y.shape[1]))
        c[0], c[1] = s, y[:-1]
        pp = PPoly(c, x)
        # numpy.interp is the definition; the PPoly is only its derivative bookkeeping.
        probe = np.concatenate([x, 0.5 * (x[1:] + x[:-1])])
        ref = np.stack([np.interp(probe, x, y[:, j]) for j in range(y.shape[1])], axis=1)
        assert np.allclose(pp(probe), ref, rtol=1e-13, atol=1e-12), "oracle self-check (linear)"
        return pp
    if fam == "hermite":
        return CubicHermiteSpline(x, y, tangents)
    if fam == "natural":
        if o.get("closed"):
            yy = np.concatenate([y, y[:1]])
            if MUTATE == "periodic-as-natural":
                return CubicSpline(x, yy, bc_type="natural")
            return CubicSpline(x, yy, bc_type="periodic")
        end = o.get("end", "natural")
        if end == "natural":
            return CubicSpline(x, y, bc_type="natural")
        if end == "not-a-knot":
            return CubicSpline(x, y, bc_type="natural" if MUTATE == "natural-for-not-a-knot"
                               else "not-a-knot")
        if end == "clamped":
            v0, v1 = (np.asarray(v, dtype=np.float64) for v in o["end_tangents"])
            if MUTATE == "clamped-swap":
                v0, v1 = v1, v0
            return CubicSpline(x, y, bc_type=((1, v0), (1, v1)))
        raise ValueError(end)
    if fam == "pchip":
        if MUTATE == "pchip-end-3-point":
            return CubicHermiteSpline(x, y, pchip_3point_slopes(x, y))
        return PchipInterpolator(x, y)
    if fam == "akima":
        a = Akima1DInterpolator(x, y)
        if MUTATE == "akima-fill-left":
            return CubicHermiteSpline(x, y, akima_fill_left_slopes(x, y, a(x, 1)))
        return PPoly(a.c, a.x, extrapolate=True)
    if fam == "makima":
        if MUTATE == "akima-for-makima":
            a = Akima1DInterpolator(x, y)
            return PPoly(a.c, a.x, extrapolate=True)
        return CubicHermiteSpline(x, y, makima_slopes(x, y))
    if fam == "monotone":
        return CubicHermiteSpline(x, y, steffen_slopes(x, y))
    if fam == "cardinal":
        return CubicHermiteSpline(x, y, cardinal_slopes(x, y, o.get("tension", 0.5),
                                                        o.get("end", "reflect")))
    raise ValueError(fam)


def eval_piece(pp, j, q, nu):
    """Piece j (one per query) of pp evaluated at q, derivative nu: (m, k)."""
    c = pp.c[:, j, :]  # (deg+1, m, k)
    dx = (q - pp.x[j])[:, None]
    deg = c.shape[0] - 1
    out = np.zeros(c.shape[1:])
    for p in range(deg + 1):
        e = deg - p
        if e >= nu:
            out += c[p] * (math.factorial(e) // math.factorial(e - nu)) * dx ** (e - nu)
    return out


def expected(pp, x, q, mode):
    """(primary, alternatives, u) for the queries q.

    primary: (3, m, k) value, d1, d2. alternatives: list of (3, m, k) accepted as well (the
    other side of a knot where a derivative jumps). u: (m,) distance beyond the ends in units
    of the end piece."""
    n = x.size
    x0, x1 = x[0], x[-1]
    if mode == "periodic":
        period = x1 - x0
        qw = x0 + np.mod(q - x0, period)
        prim = np.stack([pp(qw, nu, extrapolate=True) for nu in range(3)])
        return prim, [], np.zeros(q.size)
    below, above = q < x0, q > x1
    prim = np.stack([pp(q, nu, extrapolate=True) for nu in range(3)])
    if mode in ("linear", "clamp"):
        for mask, xe in ((below, x0), (above, x1)):
            if not mask.any():
                continue
            ve = pp(np.array([xe]), 0)[0]
            se = pp(np.array([xe]), 1)[0]
            if MUTATE == "linear-extrap-chord" and mode == "linear":
                se = (pp(np.array([x[1]]))[0] - pp(np.array([x[0]]))[0]) / (x[1] - x[0]) \
                    if xe == x0 else (pp(np.array([x[-1]]))[0] - pp(np.array([x[-2]]))[0]) / (x[-1] - x[-2])
            dq = (q[mask] - xe)[:, None]
            if mode == "clamp":
                prim[0][mask] = ve
                prim[1][mask] = 0.0
            else:
                prim[0][mask] = ve + se * dq
                prim[1][mask] = se
            prim[2][mask] = 0.0
    h = np.diff(x)
    u = np.zeros(q.size)
    u[below] = (x0 - q[below]) / h[0]
    u[above] = (q[above] - x1) / h[-1]

    # The other side of a knot: piece j-1 and piece j for q within tol of interior knot j;
    # the other branch at the ends for clamp / linear extrapolation.
    tol = KNOT_TOL_EPS * EPS32 * max(np.abs(x).max(), np.abs(q).max())
    alts = []
    jn = np.clip(np.searchsorted(x, q), 0, n - 1)
    near = np.full(q.size, -1)
    for cand in (jn - 1, jn):
        cand = np.clip(cand, 0, n - 1)
        hit = np.abs(q - x[cand]) <= tol
        near[hit] = cand[hit]
    interior = (near >= 1) & (near <= n - 2)
    if interior.any():
        for side in (-1, 0):
            alt = prim.copy()
            j = near[interior] + side
            for nu in range(3):
                alt[nu][interior] = eval_piece(pp, j, q[interior], nu)
            alts.append(alt)
    if mode in ("linear", "clamp"):
        ends = (near == 0) | (near == n - 1)
        if ends.any():
            inside_branch = prim.copy()  # the polynomial of the end piece
            outside_branch = prim.copy()  # the extrapolation formula
            qe = q[ends]
            j = np.where(near[ends] == 0, 0, n - 2)
            xe = x[near[ends]]
            for nu in range(3):
                inside_branch[nu][ends] = eval_piece(pp, j, qe, nu)
            ve = eval_piece(pp, j, xe, 0)
            se = eval_piece(pp, j, xe, 1)
            if mode == "clamp":
                outside_branch[0][ends] = ve
                outside_branch[1][ends] = 0.0
            else:
                outside_branch[0][ends] = ve + se * (qe - xe)[:, None]
                outside_branch[1][ends] = se
            outside_branch[2][ends] = 0.0
            alts += [inside_branch, outside_branch]
    return prim, alts, u


def budgets(pp, x, y, q, mode, prim, u):
    """(3, m, 1) budgets for value, d1, d2 at the queries."""
    h = np.diff(x)
    hmin, hmax = h.min(), h.max()
    Y = np.abs(y).max()
    S = max(np.abs(np.diff(pp(x), axis=0) / h[:, None]).max(), np.abs(pp(x, 1)).max())
    d2_ends = np.concatenate([eval_piece(pp, np.arange(x.size - 1), x[:-1], 2),
                              eval_piece(pp, np.arange(x.size - 1), x[1:], 2)])
    D2 = np.abs(d2_ends).max()
    D3 = np.abs(eval_piece(pp, np.arange(x.size - 1), x[:-1], 3)).max() if pp.c.shape[0] > 3 else 0.0
    X = max(np.abs(x).max(), np.abs(q).max())
    E = Y + S * hmax
    d1q = np.abs(prim[1]).max(axis=1)
    d2q = np.abs(prim[2]).max(axis=1)
    b0 = (Y + S * hmax) + X * np.maximum(S, d1q)
    b1 = (S + Y / hmin) + X * (S / hmin + np.maximum(D2, d2q))
    b2 = (D2 + S / hmin + Y / hmin ** 2) + X * (S / hmin ** 2 + D3) + 0 * u
    he = np.where(q < x[0], h[0], h[-1])
    if mode == "cubic":
        E = E + X * S
        b0 = b0 + E * ((1 + u) ** 3 - 1) + X * d1q * u
        b1 = b1 + np.where(u > 0, 3 * E * (1 + u) ** 2 / he + X * (d2q * u + d1q / he), 0.0)
        b2 = b2 + np.where(u > 0, 6 * E * (1 + u) / he ** 2 + X * (D3 * u + 2 * d2q / he), 0.0)
    elif mode == "linear":
        b0 = b0 + (E + X * S) * u
    unit = EPS32 * np.stack([b0, b1, b2])
    c = np.where(u > 0, np.array(C_BEYOND)[:, None], np.array(C_INSIDE)[:, None])
    return (c * unit)[:, :, None]


# ---------------------------------------------------------------------------------------------
# Cases.

def make_x(rng, n, offset):
    return offset + np.concatenate([[0.0], np.cumsum(rng.uniform(0.1, 2.0, n - 1))])


def offset_of(rng, kind):
    if kind == "zero":
        return 0.0
    if kind == "mixed":
        return float(rng.choice([0.0, -57.25, 1000.0, rng.uniform(-20.0, 20.0)]))
    return float(kind)


def queries_for(rng, x, n_in, mode, closed):
    """Random queries inside, the exact knots, and for extrapolation modes 20% beyond each end
    (periodic: one and a half periods on either side)."""
    x0, x1 = x[0], x[-1]
    span = x1 - x0
    parts = [rng.uniform(x0, x1, n_in), x]
    if closed or mode == "periodic":
        parts.append(rng.uniform(x0 - 1.5 * span, x0, n_in // 2))
        parts.append(rng.uniform(x1, x1 + 1.5 * span, n_in // 2))
        parts.append(x + span)
        parts.append(x - 2 * span)
    elif mode in ("cubic", "linear", "clamp"):
        parts.append(rng.uniform(x0 - 0.2 * span, x0, n_in // 2))
        parts.append(rng.uniform(x1, x1 + 0.2 * span, n_in // 2))
    q = np.concatenate(parts)
    rng.shuffle(q)
    return q


def build_cases():
    fams = [
        ("linear", {}),
        ("hermite", {}),
        ("natural", {}),
        ("natural", {"end": "natural"}),
        ("natural", {"end": "not-a-knot"}),
        ("natural", {"end": "clamped"}),
        ("monotone", {}),
        ("pchip", {}),
        ("akima", {}),
        ("makima", {}),
        ("cardinal", {}),
        ("cardinal", {"end": "duplicate"}),
        ("cardinal", {"tension": 0.3}),
        ("cardinal", {"tension": 0.8, "end": "duplicate"}),
    ]
    cases = []
    for fam, o in fams:
        # layout A: one component, shared x and queries, from 0
        cases.append(dict(family=fam, opts=o, k=1, curves=30, n=(3, 40), x_layout="shared",
                          q_layout="shared", offset="zero"))
        # layout B: three components, one x and one query row per curve, offsets incl. 1000
        cases.append(dict(family=fam, opts=o, k=3, curves=25, n=(3, 40), x_layout="per-curve",
                          q_layout="per-curve", offset="mixed"))
        # layout C: few points, shared x from a negative offset, per-curve queries
        cases.append(dict(family=fam, opts=o, k=2, curves=40, n=(3, 6), x_layout="shared",
                          q_layout="per-curve", offset=-37.5))
        if o.get("end") in (None, "reflect", "natural") or fam == "natural":
            for mode in ("cubic", "linear", "clamp"):
                if fam == "linear" and mode == "cubic":
                    continue
                cases.append(dict(family=fam, opts=dict(o, extrapolate=mode), k=2, curves=20,
                                  n=(3, 40), x_layout="per-curve", q_layout="per-curve",
                                  offset="mixed"))
    for k in (1, 3):
        for n in (3, 4, 5):
            cases.append(dict(family="natural", opts={"end": "not-a-knot"}, k=k, curves=20,
                              n=(n, n), x_layout="per-curve", q_layout="per-curve",
                              offset="mixed"))
            cases.append(dict(family="natural", opts={"end": "not-a-knot", "extrapolate": "cubic"},
                              k=k, curves=20, n=(n, n), x_layout="shared", q_layout="shared",
                              offset=3.0))
        cases.append(dict(family="natural", opts={"end": "clamped"}, k=k, curves=20, n=(3, 3),
                          x_layout="shared", q_layout="per-curve", offset="zero"))
        # periodic: closed natural curves, queries inside and beyond (wrapped)
        cases.append(dict(family="natural", opts={"closed": True}, k=k, curves=25, n=(3, 40),
                          x_layout="shared" if k == 1 else "per-curve",
                          q_layout="shared" if k == 1 else "per-curve", offset="mixed"))
        cases.append(dict(family="natural", opts={"closed": True}, k=k, curves=20, n=(3, 3),
                          x_layout="per-curve", q_layout="per-curve", offset="zero"))
    cases.append(dict(family="natural", opts={"closed": True, "extrapolate": "periodic"}, k=2,
                      curves=20, n=(4, 30), x_layout="per-curve", q_layout="per-curve",
                      offset="mixed"))
    # float32 points files
    for fam, o in (("pchip", {}), ("natural", {"end": "not-a-knot"}), ("hermite", {}),
                   ("makima", {"extrapolate": "cubic"})):
        cases.append(dict(family=fam, opts=o, k=2, curves=30, n=(3, 40), x_layout="per-curve",
                          q_layout="per-curve", offset="mixed", dtype="float32"))
    # plateaus and straight runs: Akima's undefined-slope fill and makima's flat handling
    for fam in ("akima", "makima", "pchip", "monotone"):
        cases.append(dict(family=fam, opts={}, k=2, curves=20, n=(6, 20), x_layout="per-curve",
                          q_layout="per-curve", offset="zero", data="plateaus"))
    # one curve: points (n, k), inline "x" and "at_x"
    for fam, o in (("natural", {"end": "not-a-knot"}), ("akima", {"extrapolate": "linear"}),
                   ("natural", {"closed": True})):
        cases.append(dict(family=fam, opts=o, k=3, curves=1, n=(3, 12), x_layout="inline",
                          q_layout="inline", offset="mixed"))
    # long curves, solved in blocks (65,536 points and more), on every device
    for o in ({}, {"end": "not-a-knot"}, {"end": "clamped"}, {"closed": True}):
        cases.append(dict(family="natural", opts=o, k=2, curves=2, n=(70001, 70001),
                          x_layout="per-curve", q_layout="per-curve", offset="mixed", long=True))
    for i, c in enumerate(cases):
        c["seed_offset"] = i
        c.setdefault("dtype", "float64")
        c.setdefault("data", "uniform")
    return cases


def case_name(c):
    o = ",".join(f"{k}={v}" for k, v in c["opts"].items())
    return (f"{c['family']}[{o}] k={c['k']} n={c['n'][0]}..{c['n'][1]} x={c['x_layout']} "
            f"q={c['q_layout']} off={c['offset']} {c['dtype']}{' ' + c['data'] if c['data'] != 'uniform' else ''}")


def make_data(c, seed):
    rng = np.random.default_rng([seed, c["seed_offset"]])
    n = int(rng.integers(c["n"][0], c["n"][1] + 1))
    k, nc = c["k"], c["curves"]
    closed = bool(c["opts"].get("closed"))
    nx = n + 1 if closed else n
    if c["x_layout"] == "shared":
        x = make_x(rng, nx, offset_of(rng, c["offset"]))
        xs = [x] * nc
    else:
        xs = [make_x(rng, nx, offset_of(rng, c["offset"])) for _ in range(nc)]
    if c["data"] == "plateaus":
        # integer knots and values built from flat, straight and jumping runs
        xs = [np.cumsum(rng.integers(1, 3, nx)).astype(np.float64) for _ in range(nc)]
        steps = rng.choice([0.0, 0.0, 1.0, -1.0, 2.0], size=(nc, n - 1, k))
        ys = np.concatenate([rng.integers(-3, 4, (nc, 1, k)), steps], axis=1).cumsum(axis=1)
        ys = ys.astype(np.float64)
        # make some runs straight in x (constant chord slope on uneven knots)
        for ci in range(0, nc, 3):
            ys[ci, :, 0] = 0.5 * xs[ci][:n]
    else:
        ys = rng.uniform(-10.0, 10.0, (nc, n, k))
    if c["dtype"] == "float32":
        ys = ys.astype(np.float32).astype(np.float64)  # the data is what the file holds
    tangents = rng.uniform(-15.0, 15.0, (nc, n, k)) if c["family"] == "hermite" else None
    o = dict(c["opts"])
    if o.get("end") == "clamped":
        o["end_tangents"] = rng.uniform(-8.0, 8.0, (2, k)).round(3).tolist()
    mode = o.get("extrapolate", "periodic" if closed else "error")
    n_in = 40
    if c["q_layout"] == "shared":
        q = queries_for(rng, xs[0], n_in, mode, closed)
        qs = [q] * nc
    else:
        qs = [queries_for(rng, xs[i], n_in, mode, closed) for i in range(nc)]
    return dict(n=n, xs=xs, ys=ys, tangents=tangents, opts=o, qs=qs, mode=mode)


def write_job(c, d, folder):
    entry = {"type": c["family"]}
    for key, v in d["opts"].items():
        if key == "end" and v == "clamped":
            entry["end"] = "clamped"
        else:
            entry[key] = v
    dtype = np.float32 if c["dtype"] == "float32" else np.float64
    ys = d["ys"][0] if c["x_layout"] == "inline" else d["ys"]
    np.save(os.path.join(folder, "points.npy"), np.ascontiguousarray(ys.astype(dtype)))
    entry["points_npy"] = "points.npy"
    if c["x_layout"] == "inline":
        entry["x"] = d["xs"][0].tolist()
        entry["at_x"] = d["qs"][0].tolist()
    elif c["x_layout"] == "shared":
        np.save(os.path.join(folder, "x.npy"), d["xs"][0])
    else:
        np.save(os.path.join(folder, "x.npy"), np.stack(d["xs"]))
    if c["x_layout"] != "inline":
        entry["x_npy"] = "x.npy"
    if c["q_layout"] == "inline":
        pass
    elif c["q_layout"] == "shared":
        np.save(os.path.join(folder, "at_x.npy"), d["qs"][0])
    else:
        np.save(os.path.join(folder, "at_x.npy"), np.stack(d["qs"]))
    if c["q_layout"] != "inline":
        entry["at_x_npy"] = "at_x.npy"
    if d["tangents"] is not None:
        np.save(os.path.join(folder, "tangents.npy"), d["tangents"].astype(dtype))
        entry["tangents_npy"] = "tangents.npy"
    job = os.path.join(folder, "job.json")
    with open(job, "w") as f:
        json.dump({"curves": [entry]}, f, indent=1)
    return job, entry


def run_tool(tool, device, job, out):
    # On the device, under the validation layer: any message makes the exit status 3.
    cmd = [tool, "--device", device] + ([] if device == "cpu" else ["--validation", "--pipeline-cache", PIPELINE_CACHE]) + ["eval", "--job", job, "--out", out, "--dense",
           "--derivatives", "2"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    return r, cmd


# ---------------------------------------------------------------------------------------------

def expectations(c, d):
    """Per curve: (primary, alternatives, budgets), all (3, m, k) or (3, m, 1)."""
    res = []
    for ci in range(len(d["xs"])):
        x, y, q = d["xs"][ci], d["ys"][ci], d["qs"][ci]
        tan = d["tangents"][ci] if d["tangents"] is not None else None
        pp = build_model(dict(c, opts=d["opts"]), x, y, tan)
        prim, alts, u = expected(pp, x, q, d["mode"])
        res.append((prim, alts, budgets(pp, x, y, q, d["mode"], prim, u)))
    return res


def compare_case(d, expect, results, name):
    """results: (3, curves, m, k) float32 from the tool. Returns (max ratio per order, failures)."""
    worst = np.zeros((2, 3))  # rows: queries inside [x0, x_end], queries beyond
    failures = []
    for ci, (prim, alts, b) in enumerate(expect):
        x, q = d["xs"][ci], d["qs"][ci]
        got = results[:, ci].astype(np.float64)
        err = np.abs(got - prim)
        for alt in alts:
            err = np.minimum(err, np.abs(got - alt))
        err[~np.isfinite(got)] = np.inf
        ratio = err / b
        out = (q < x[0]) | (q > x[-1])
        for row, sel in ((0, ~out), (1, out)):
            if sel.any():
                worst[row] = np.maximum(worst[row], ratio[:, sel].reshape(3, -1).max(axis=1))
        bad = np.argwhere(ratio > 1.0)
        for nu, qi, comp in bad[:4]:
            failures.append(
                f"FAIL {name}: curve {ci}, query {qi} (x = {q[qi]!r}), component {comp}, "
                f"{['value', 'd1', 'd2'][nu]}: expected {prim[nu, qi, comp]!r}, got "
                f"{got[nu, qi, comp]!r}, error {err[nu, qi, comp]:.3e}, budget {b[nu, qi, 0]:.3e}")
        if len(bad) > 4:
            failures.append(f"FAIL {name}: curve {ci}: {len(bad) - 4} more comparisons over budget")
    return worst, failures


def refusal_check(tool, device, folder):
    """A query outside [x0, x_end] without "extrapolate" must be refused."""
    x = np.array([0.0, 1.0, 2.5])
    job = os.path.join(folder, "refuse.json")
    with open(job, "w") as f:
        json.dump({"curves": [{"type": "pchip", "points": [[0.0], [1.0], [0.0]], "x": x.tolist(),
                               "at_x": [0.5, 2.6]}]}, f)
    r, cmd = run_tool(tool, device, job, os.path.join(folder, "refuse.npy"))
    if r.returncode == 0:
        return [f"FAIL refusal [{device}]: a query beyond x_end without \"extrapolate\" was accepted"]
    return []


def fmt3(w):
    return " ".join(f"{v:.3f}" for v in w)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("tool", help="path of the vkinterp binary")
    ap.add_argument("--gpu", action="store_true",
                    help="also run with --device auto: the first two cases of each family and every closed one "
                         "(the device agrees with the CPU reference bit for bit in the conformance suites; this "
                         "checks the command line's path there)")
    ap.add_argument("--gpu-all", action="store_true", help="with --gpu, run every case on the device")
    ap.add_argument("--seed", type=int, default=20240611)
    ap.add_argument("--only", default="", help="run only the cases whose name holds this")
    ap.add_argument("--keep", default="", help="write the case folders here and keep them")
    ap.add_argument("--mutate", default="", choices=[""] + sorted(MUTATIONS),
                    help="replace one expectation by a wrong one; the script must then fail")
    ap.add_argument("--unit-budgets", action="store_true",
                    help="calibration: all budget constants 1, so the ratios are error / unit budget")
    args = ap.parse_args()
    global MUTATE, C_INSIDE, C_BEYOND
    MUTATE = args.mutate
    if args.unit_budgets:
        C_INSIDE = C_BEYOND = (1.0, 1.0, 1.0)
    tool = os.path.abspath(args.tool)
    if not os.access(tool, os.X_OK):
        print(f"error: {tool} is not an executable", file=sys.stderr)
        return 2
    devices = ["cpu"] + (["auto"] if args.gpu else [])
    t_start = time.time()
    base = args.keep or tempfile.mkdtemp(prefix="vkinterp-scipy-")
    os.makedirs(base, exist_ok=True)
    global PIPELINE_CACHE
    PIPELINE_CACHE = os.path.join(base, "pipelines.bin")
    failures = []
    family_worst = {}
    try:
        for dev in devices:
            failures += refusal_check(tool, dev, base)
        seen = {}
        for i, c in enumerate(build_cases()):
            name = case_name(c)
            if args.only and args.only not in name:
                continue
            fam = c["family"] + ("-" + c["opts"]["end"] if "end" in c["opts"] else "") + \
                ("-closed" if c["opts"].get("closed") else "")
            seen[fam] = seen.get(fam, 0) + 1
            on_device = args.gpu_all or seen[fam] <= 2 or c["opts"].get("closed") or c.get("long")
            case_devices = [dev for dev in devices if dev == "cpu" or on_device]
            folder = os.path.join(base, f"case{i:03d}")
            os.makedirs(folder, exist_ok=True)
            d = make_data(c, args.seed)
            job, entry = write_job(c, d, folder)
            expect = expectations(c, d)
            for dev in case_devices:
                out = os.path.join(folder, f"out-{dev}.npy")
                r, cmd = run_tool(tool, dev, job, out)
                label = f"{name} [{dev}]"
                if r.returncode != 0:
                    failures.append(f"FAIL {label}: vkinterp exited {r.returncode}: "
                                    f"{(r.stderr or r.stdout).strip()}\n  job: {json.dumps(entry)}"
                                    f"\n  command: {' '.join(cmd)}")
                    print(f"case {i:3d} {label}: REFUSED / ERROR")
                    continue
                arrs = [np.load(p) for p in (out, out[:-4] + ".d1.npy", out[:-4] + ".d2.npy")]
                want = (c["curves"], d["qs"][0].size, c["k"])
                if any(a.shape != want or a.dtype != np.float32 for a in arrs):
                    failures.append(f"FAIL {label}: output shapes/dtypes "
                                    f"{[(a.shape, str(a.dtype)) for a in arrs]}, expected {want} float32")
                    print(f"case {i:3d} {label}: BAD SHAPE")
                    continue
                worst, fl = compare_case(d, expect, np.stack(arrs), label)
                failures += fl
                fw = family_worst.setdefault((fam, dev), np.zeros((2, 3)))
                family_worst[(fam, dev)] = np.maximum(fw, worst)
                status = "ok" if not fl else "FAIL"
                print(f"case {i:3d} {label}: max error/budget (value, d1, d2) inside "
                      f"{fmt3(worst[0])}" + (f", beyond {fmt3(worst[1])}" if d["mode"] != "error" else "")
                      + f" {status}")
    finally:
        if not args.keep:
            shutil.rmtree(base, ignore_errors=True)
    print("per family, largest error/budget (value d1 d2), queries inside [x0, x_end] and beyond:")
    for (fam, dev), w in sorted(family_worst.items()):
        print(f"  {fam:20s} [{dev}] inside {fmt3(w[0])}  beyond {fmt3(w[1])}")
    for f in failures:
        print(f)
    elapsed = time.time() - t_start
    if failures:
        if MUTATE == "akima-fill-left":
            print(f"({FILLS} slopes of the Akima cases were undefined and differ from the left chord)")
        print(f"FAILED: {len(failures)} failure lines ({elapsed:.1f} s)"
              + (f" [mutation {MUTATE}]" if MUTATE else ""))
        return 1
    if MUTATE == "akima-fill-left":
        print(f"({FILLS} slopes of the Akima cases were undefined and differ from the left chord)")
    print(f"PASSED ({elapsed:.1f} s)" + (f" [mutation {MUTATE}: it should have failed]" if MUTATE else ""))
    return 0


MUTATE = ""
FILLS = 0
PIPELINE_CACHE = ""

if __name__ == "__main__":
    sys.exit(main())
