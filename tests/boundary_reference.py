"""Independent high-precision reference of the sticking boundary g_s(beta).

The scaled equations of the default formulation (docs/integrator.md §1,
:mod:`cohesive.integrator.kernels`), written out here again without the
package's kernels,

    dx/ds = w,  dw/ds = -(5/4) [F_el(x) S(x) + beta F_el'(x) w],
    dt/ds = S(x),  dj/ds = (15/8) x^3 S(x),

F_el = x^6 - (3/2) g x^3, S = 4 x^3 - g, F_el' = 6 x^5 - (9/2) c g x^2
(c = 1 for the consistent law, 1/sqrt(2) for the paper's), are integrated
from contact start (x = g^(1/3), w = 1) by a Taylor series method of order
:data:`ORDER` in double-double arithmetic (~32 significant digits) with
step control from the last two coefficients (Jorba & Zou 2005) at a local
tolerance of :data:`TOL` (relative to the state's largest component).  The
vector field is polynomial, so the Taylor coefficients follow from
convolutions (products of series).

The boundary is the root of the smooth residual R(ln g): the energy E =
w^2/2 + (5/4) Phi(x) minus E_break = (5/4) Phi(x_b) at the first event of
the recovery, either the break point x = x_b = (3g/4)^(1/3) (R = e^2/2 >= 0:
separated) or the turning point w = 0 before it (R < 0: stuck).  R is
continuous and monotone through the boundary (near it the trajectory is
tangent to x = x_b and R ~ E_local - E_break on both sides), so a bracketing
root finder converges to ~1e-15 in ln g.  Only the pull-off break is
supported (the trap argument needs E to be non-increasing).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit
from scipy.optimize import brentq

#: order of the Taylor series
ORDER = 32
#: local error tolerance of one step, relative to max(|x|, |w|)
TOL = 1e-30
_MAX_STEPS = 2_000_000


# --------------------------------------------------------------------------
# double-double arithmetic (hi, lo) pairs
# --------------------------------------------------------------------------
@njit(cache=True)
def _fast_two_sum(a, b):
    s = a + b
    return s, b - (s - a)


@njit(cache=True)
def _two_sum(a, b):
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


@njit(cache=True)
def _split(a):
    t = 134217729.0 * a
    hi = t - (t - a)
    return hi, a - hi


@njit(cache=True)
def _two_prod(a, b):
    p = a * b
    ah, al = _split(a)
    bh, bl = _split(b)
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


@njit(cache=True)
def dd_add(ah, al, bh, bl):
    """(a + b) in double-double."""
    s, e = _two_sum(ah, bh)
    t, f = _two_sum(al, bl)
    e += t
    s, e = _fast_two_sum(s, e)
    e += f
    return _fast_two_sum(s, e)


@njit(cache=True)
def dd_mul(ah, al, bh, bl):
    """(a b) in double-double."""
    p, e = _two_prod(ah, bh)
    e += ah * bl + al * bh
    return _fast_two_sum(p, e)


@njit(cache=True)
def dd_div(ah, al, bh, bl):
    """(a / b) in double-double (three correction terms)."""
    q1 = ah / bh
    ph, pl = dd_mul(q1, 0.0, bh, bl)
    rh, rl = dd_add(ah, al, -ph, -pl)
    q2 = rh / bh
    ph, pl = dd_mul(q2, 0.0, bh, bl)
    rh, rl = dd_add(rh, rl, -ph, -pl)
    q3 = rh / bh
    q1, q2 = _fast_two_sum(q1, q2)
    return dd_add(q1, q2, q3, 0.0)


@njit(cache=True)
def dd_cbrt(ah, al):
    """a^(1/3) of a positive double-double a, in double-double (two Newton steps)."""
    yh, yl = ah ** (1.0 / 3.0), 0.0
    for _ in range(2):
        y2h, y2l = dd_mul(yh, yl, yh, yl)
        qh, ql = dd_div(ah, al, y2h, y2l)  # a / y^2
        dh, dl = dd_add(qh, ql, -yh, -yl)
        dh, dl = dd_div(dh, dl, 3.0, 0.0)
        yh, yl = dd_add(yh, yl, dh, dl)
    return yh, yl


@njit(cache=True)
def _conv(a, b, k):
    """Coefficient k of the product of the series a, b ([n, 2] arrays of (hi, lo))."""
    sh, sl = 0.0, 0.0
    for i in range(k + 1):
        ph, pl = dd_mul(a[i, 0], a[i, 1], b[k - i, 0], b[k - i, 1])
        sh, sl = dd_add(sh, sl, ph, pl)
    return sh, sl


@njit(cache=True)
def _lin(c1, a, c2, b, k):
    """c1 a[k] + c2 b[k] with double-double scalars c1, c2 ((hi, lo) tuples)."""
    ph, pl = dd_mul(c1[0], c1[1], a[k, 0], a[k, 1])
    qh, ql = dd_mul(c2[0], c2[1], b[k, 0], b[k, 1])
    return dd_add(ph, pl, qh, ql)


@njit(cache=True)
def _potential(xh, xl, g, g2):
    """Phi(x) = x^4 ((2/5) x^6 - g x^3 + (3/8) g^2) in double-double (g2 = g^2 as (hi, lo))."""
    x2 = dd_mul(xh, xl, xh, xl)
    x3 = dd_mul(x2[0], x2[1], xh, xl)
    x4 = dd_mul(x2[0], x2[1], x2[0], x2[1])
    x6 = dd_mul(x3[0], x3[1], x3[0], x3[1])
    two_fifths = dd_div(2.0, 0.0, 5.0, 0.0)
    a = dd_mul(two_fifths[0], two_fifths[1], x6[0], x6[1])
    b = dd_mul(g, 0.0, x3[0], x3[1])
    c = dd_mul(0.375, 0.0, g2[0], g2[1])
    s = dd_add(a[0], a[1], -b[0], -b[1])
    s = dd_add(s[0], s[1], c[0], c[1])
    return dd_mul(x4[0], x4[1], s[0], s[1])


# --------------------------------------------------------------------------
# Taylor coefficients, evaluation, events
# --------------------------------------------------------------------------
@njit(cache=True)
def _coefficients(xs, ws, k7g, k15g2, k45cg, g, beta, Y, A):
    """Taylor coefficients of (x, w, t, j) at a state (xs, ws) into Y [4, ORDER+1, 2] (t, j from 0).

    A [6, ORDER+1, 2] holds the series of x^2, x^3, x^5, x^6, x^9, F_el'(x).
    """
    x, w, t, j = Y[0], Y[1], Y[2], Y[3]
    x2, x3, x5, x6, x9, q = A[0], A[1], A[2], A[3], A[4], A[5]
    x[0, 0], x[0, 1] = xs
    w[0, 0], w[0, 1] = ws
    t[0, 0] = t[0, 1] = j[0, 0] = j[0, 1] = 0.0
    for k in range(ORDER):
        x2[k, 0], x2[k, 1] = _conv(x, x, k)
        x3[k, 0], x3[k, 1] = _conv(x2, x, k)
        x5[k, 0], x5[k, 1] = _conv(x3, x2, k)
        x6[k, 0], x6[k, 1] = _conv(x3, x3, k)
        x9[k, 0], x9[k, 1] = _conv(x6, x3, k)
        q[k, 0], q[k, 1] = _lin((6.0, 0.0), x5, (-k45cg[0], -k45cg[1]), x2, k)
        # P = F_el S = 4 x^9 - 7 g x^6 + (3/2) g^2 x^3
        p = _lin((4.0, 0.0), x9, (-k7g[0], -k7g[1]), x6, k)
        p3 = dd_mul(k15g2[0], k15g2[1], x3[k, 0], x3[k, 1])
        p = dd_add(p[0], p[1], p3[0], p3[1])
        qw = _conv(q, w, k)
        qw = dd_mul(beta, 0.0, qw[0], qw[1])
        d = float(k + 1)
        x[k + 1, 0], x[k + 1, 1] = dd_div(w[k, 0], w[k, 1], d, 0.0)
        s = dd_add(p[0], p[1], qw[0], qw[1])
        s = dd_mul(-1.25, 0.0, s[0], s[1])
        w[k + 1, 0], w[k + 1, 1] = dd_div(s[0], s[1], d, 0.0)
        s = dd_mul(4.0, 0.0, x3[k, 0], x3[k, 1])
        if k == 0:
            s = dd_add(s[0], s[1], -g, 0.0)
        t[k + 1, 0], t[k + 1, 1] = dd_div(s[0], s[1], d, 0.0)
        s = _lin((4.0, 0.0), x6, (-g, 0.0), x3, k)
        s = dd_mul(1.875, 0.0, s[0], s[1])
        j[k + 1, 0], j[k + 1, 1] = dd_div(s[0], s[1], d, 0.0)


@njit(cache=True)
def _horner(c, sigma):
    """sum_k c[k] sigma^k in double-double (c [ORDER+1, 2])."""
    vh, vl = c[ORDER, 0], c[ORDER, 1]
    for k in range(ORDER - 1, -1, -1):
        vh, vl = dd_mul(vh, vl, sigma, 0.0)
        vh, vl = dd_add(vh, vl, c[k, 0], c[k, 1])
    return vh, vl


@njit(cache=True)
def _root(c, target, a, b):
    """sigma in [a, b] with c(sigma) = target (c(a) - target, c(b) - target of opposite signs), by bisection."""
    fa = _horner(c, a)
    sa = dd_add(fa[0], fa[1], -target[0], -target[1])[0] > 0.0
    for _ in range(200):
        m = 0.5 * (a + b)
        if m == a or m == b:
            break
        fm = _horner(c, m)
        if (dd_add(fm[0], fm[1], -target[0], -target[1])[0] > 0.0) == sa:
            a = m
        else:
            b = m
    return 0.5 * (a + b)


@njit(cache=True)
def _step_size(Y, xs, ws, tol):
    """Step from the last two coefficients of x and w (Jorba & Zou): last term ~ tol max(|x|, |w|)."""
    scale = max(abs(xs[0]), abs(ws[0]))
    h = math.inf
    for comp in range(2):
        for k in (ORDER - 1, ORDER):
            a = abs(Y[comp, k, 0])
            if a > 0.0:
                h = min(h, (tol * scale / a) ** (1.0 / k))
    return 0.9 * h


@njit(cache=True)
def _recovery_event(Y, xb):
    """First event of a recovery step: (kind, sigma); kind 0 none, 1 break point, 2 turning point."""
    n_sub = 16
    h = Y[4, 0, 0]
    prev = 0.0
    for i in range(1, n_sub + 1):
        s = h * i / n_sub
        x = _horner(Y[0], s)
        w = _horner(Y[1], s)
        if w[0] >= 0.0:
            st = _root(Y[1], (0.0, 0.0), prev, s)
            xt = _horner(Y[0], st)
            if dd_add(xt[0], xt[1], -xb[0], -xb[1])[0] > 0.0:
                return 2, st
            return 1, _root(Y[0], xb, prev, st)
        if dd_add(x[0], x[1], -xb[0], -xb[1])[0] <= 0.0:
            return 1, _root(Y[0], xb, prev, s)
        prev = s
    return 0, h


@njit(cache=True)
def collide(g, beta, c, tol):
    """One collision of the reference (pull-off break, law constant c as a double-double pair,
    local tolerance tol, e.g. :data:`TOL`).

    Returns (R, e, t_col, J, J_comp, x_max, n_steps): R = E - E_break at the
    first recovery event [F_H delta_H] (> 0 separated, < 0 stuck), e the exit
    speed (0 if stuck), t_col [delta_H/v0], J = g j and J_comp [m* v0], x_max
    = sqrt(a_max/a_H).  n_steps < 0: the step limit was reached.
    """
    Y = np.zeros((5, ORDER + 1, 2))  # x, w, t, j; Y[4, 0, 0] carries the step
    A = np.zeros((6, ORDER + 1, 2))
    g2 = dd_mul(g, 0.0, g, 0.0)
    k7g = dd_mul(7.0, 0.0, g, 0.0)
    k15g2 = dd_mul(1.5, 0.0, g2[0], g2[1])
    k45cg = dd_mul(4.5, 0.0, c[0], c[1])
    k45cg = dd_mul(k45cg[0], k45cg[1], g, 0.0)
    xs = dd_cbrt(g, 0.0)
    a = dd_mul(0.75, 0.0, g, 0.0)
    xb = dd_cbrt(a[0], a[1])
    eb = _potential(xb[0], xb[1], g, g2)
    eb = dd_mul(1.25, 0.0, eb[0], eb[1])
    ws = (1.0, 0.0)
    ts = (0.0, 0.0)
    js = (0.0, 0.0)
    phase = 0
    jc = 0.0
    xm = 0.0
    for n in range(_MAX_STEPS):
        _coefficients(xs, ws, k7g, k15g2, k45cg, g, beta, Y, A)
        h = _step_size(Y, xs, ws, tol)
        kind = 0
        if phase == 0:
            w_end = _horner(Y[1], h)
            if w_end[0] <= 0.0:
                h = _root(Y[1], (0.0, 0.0), 0.0, h)
                kind = 3
        else:
            Y[4, 0, 0] = h
            kind, h = _recovery_event(Y, xb)
        xn, wn = _horner(Y[0], h), _horner(Y[1], h)
        tn, jn = _horner(Y[2], h), _horner(Y[3], h)
        ts = dd_add(ts[0], ts[1], tn[0], tn[1])
        js = dd_add(js[0], js[1], jn[0], jn[1])
        xs, ws = xn, wn
        if kind == 3:
            phase = 1
            ws = (0.0, 0.0)
            jc = g * js[0]
            xm = xs[0]
        if kind == 1 or kind == 2 or phase == 0:
            e = _potential(xs[0], xs[1], g, g2)
            e = dd_mul(1.25, 0.0, e[0], e[1])
            w2 = dd_mul(0.5 * ws[0], 0.5 * ws[1], ws[0], ws[1])
            e = dd_add(e[0], e[1], w2[0], w2[1])
            r = dd_add(e[0], e[1], -eb[0], -eb[1])
            if kind == 1 or kind == 2 or r[0] < 0.0:  # separated, turned back, or trapped in compression
                ex = -ws[0] if kind == 1 else 0.0
                if phase == 0:
                    xm = xs[0]
                return r[0] + r[1], ex, ts[0], g * js[0], jc, xm, n + 1
    return math.nan, math.nan, math.nan, math.nan, math.nan, math.nan, -1


# --------------------------------------------------------------------------
# Python level
# --------------------------------------------------------------------------
def law_constant(law: int) -> tuple[float, float]:
    """c of the dissipation law (0 consistent: 1, 1 paper: 1/sqrt(2)) as a double-double pair."""
    if law == 0:
        return 1.0, 0.0
    import mpmath

    with mpmath.workdps(50):
        v = mpmath.sqrt(mpmath.mpf(1) / 2)
        hi = float(v)
        return hi, float(v - hi)


def reference_collision(g: float, beta: float, law: int = 0, tol: float = TOL) -> dict:
    """The reference's outputs at (g, beta) (pull-off break): R, e, t_col, J, J_comp, x_max, n_steps."""
    keys = ("R", "e", "t_col", "J", "J_comp", "x_max", "n_steps")
    return dict(zip(keys, collide(float(g), float(beta), law_constant(law), tol)))


def residual(ln_g: float, beta: float, law: int = 0, tol: float = TOL) -> float:
    """R(ln g) = E - E_break at the first recovery event [F_H delta_H]: > 0 separated, < 0 stuck."""
    r = collide(math.exp(ln_g), float(beta), law_constant(law), tol)
    if r[6] < 0:
        raise RuntimeError(f"reference: step limit at g = {math.exp(ln_g)!r}, beta = {beta!r}")
    return r[0]


def reference_boundary(beta: float, ln_g_guess: float, law: int = 0, width: float = 1e-5,
                       xtol: float = 1e-15, tol: float = TOL) -> float:
    """ln g_s(beta), the root of :func:`residual` near ln_g_guess (the bracket widens by 10x until it holds)."""
    for _ in range(8):
        lo, hi = ln_g_guess - width, ln_g_guess + width
        r_lo, r_hi = residual(lo, beta, law, tol), residual(hi, beta, law, tol)
        if r_lo > 0.0 > r_hi:
            return brentq(residual, lo, hi, args=(beta, law, tol), xtol=xtol, rtol=4.0 * np.finfo(float).eps)
        width *= 10.0
    raise RuntimeError(f"reference boundary not bracketed near ln g = {ln_g_guess} at beta = {beta}")
