"""1-D wall-normal channel flow of the channel scene (docs/scenes.md, section 3).

The flow between no-slip walls at y = 0 and y = H is homogeneous in x and z,
so u(y, t) obeys

    du/dt = G(t) + nu d2u/dy2 + s(y, t),   u(0) = u(H) = 0,

with G(t) = -(1/rho) dp/dx chosen at every step so that the bulk velocity
(1/H) int_0^H u dy equals U (fixed flow rate), and s the plane-averaged
particle drag reaction (two-way coupling; zero one-way).

Discretisation: nodes y_k = k H/nf, second-order central differences,
implicit Euler in time (unconditionally stable, monotone from the impulsive
start).  The flow-rate constraint is imposed exactly by superposition: with
A = I - dt nu D2, solve A u* = u^n + dt s and A e = dt (precomputed),
then u^{n+1} = u* + G e with G = (U - <u*>)/<e>, <.> the trapezoidal bulk
average.

Analytic check: :func:`startup_constant_flux` is the series solution of the
impulsively started constant-flow-rate channel (derived in docs/scenes.md);
the discrete solution started from rest converges to it.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def _solve_constant_tridiagonal(alpha, rhs, out):
    """Solve (1 + 2 alpha) x_k - alpha (x_{k-1} + x_{k+1}) = rhs_k, k = 1..nf-1,
    x_0 = x_nf = 0 (Thomas algorithm); writes x into ``out``."""
    nf = rhs.shape[0] - 1
    m = nf - 1
    cp = np.empty(m)
    dp = np.empty(m)
    diag = 1.0 + 2.0 * alpha
    cp[0] = -alpha / diag
    dp[0] = rhs[1] / diag
    for k in range(1, m):
        den = diag + alpha * cp[k - 1]
        cp[k] = -alpha / den
        dp[k] = (rhs[k + 1] + alpha * dp[k - 1]) / den
    out[0] = 0.0
    out[nf] = 0.0
    out[m] = dp[m - 1]
    for k in range(m - 2, -1, -1):
        out[k + 1] = dp[k] - cp[k] * out[k + 2]


@njit(cache=True)
def bulk_velocity(u):
    """Trapezoidal bulk average (1/H) int u dy of nodal values with u_0 = u_nf = 0."""
    nf = u.shape[0] - 1
    s = 0.5 * (u[0] + u[nf])
    for k in range(1, nf):
        s += u[k]
    return s / nf


@njit(cache=True)
def unit_forcing_response(nf, H, nu, dt):
    """Response e of one implicit step to a unit body acceleration: A e = dt."""
    dy = H / nf
    alpha = nu * dt / (dy * dy)
    rhs = np.full(nf + 1, dt)
    e = np.empty(nf + 1)
    _solve_constant_tridiagonal(alpha, rhs, e)
    return e


@njit(cache=True)
def channel_step(u, src, e_resp, H, nu, rho_f, U, Lx, Lz, dt):
    """One implicit step of the fixed-flow-rate channel (u updated in place).

    Parameters
    ----------
    u : ndarray, shape (nf + 1,)
        Nodal velocity [m/s].
    src : ndarray, shape (nf + 1,)
        x-momentum given to the fluid at each node during the step [kg m/s]
        (zero for one-way coupling).
    e_resp : ndarray
        :func:`unit_forcing_response` for this nf, dt.
    H, nu, rho_f : float
        Channel height [m], kinematic viscosity [m^2/s], density [kg/m^3].
    U : float
        Bulk velocity held fixed [m/s].
    Lx, Lz : float
        Periodic lengths [m] (the volume of a node slab is Lx Lz dy).
    dt : float
        Step [s].

    Returns
    -------
    float
        The driving acceleration G = -(1/rho) dp/dx [m/s^2] of the step.
    """
    nf = u.shape[0] - 1
    dy = H / nf
    alpha = nu * dt / (dy * dy)
    vol = rho_f * Lx * Lz * dy
    rhs = np.empty(nf + 1)
    for k in range(nf + 1):
        rhs[k] = u[k] + src[k] / vol
    _solve_constant_tridiagonal(alpha, rhs, u)
    G = (U - bulk_velocity(u)) / bulk_velocity(e_resp)
    for k in range(nf + 1):
        u[k] += G * e_resp[k]
    return G


@njit(cache=True)
def spin_up(u, nsteps, dt, H, nu, U):
    """Advance the particle-free channel ``nsteps`` steps; returns the last G [m/s^2]."""
    nf = u.shape[0] - 1
    e = unit_forcing_response(nf, H, nu, dt)
    src = np.zeros(nf + 1)
    G = 0.0
    for _ in range(nsteps):
        G = channel_step(u, src, e, H, nu, 1.0, U, 1.0, 1.0, dt)
    return G


def poiseuille(y, H, U):
    """Plane Poiseuille profile of bulk velocity U [m/s]: 6 U y (H - y)/H^2."""
    y = np.asarray(y, dtype=float)
    return 6.0 * U * y * (H - y) / H**2


def startup_eigenvalues(n_terms):
    """The first n_terms positive roots of tan(l) = l (l_n in (n pi, n pi + pi/2))."""
    from scipy.optimize import brentq  # lazily: scipy.optimize costs every scene job ~0.3 s of import

    out = np.empty(n_terms)
    for n in range(1, n_terms + 1):
        a = n * math.pi + 1e-12
        b = n * math.pi + 0.5 * math.pi - 1e-12
        out[n - 1] = brentq(lambda x: math.sin(x) - x * math.cos(x), a, b, xtol=1e-14, rtol=1e-15)
    return out


def startup_constant_flux(y, t, H, nu, U, n_terms=400):
    """Impulsively started channel flow at a fixed flow rate (series solution).

    With eta = 2y/H - 1, h = H/2 and l_n the roots of tan l = l,

        u = (3/2) U (1 - eta^2)
            + sum_n 2 U cos(l_n)/sin^2(l_n) (cos(l_n eta) - cos l_n) exp(-l_n^2 nu t/h^2).

    At t = 0+ this is the plug u = U (the fluid starts from rest; holding
    the flow rate from t = 0 sets it into plug motion instantly).

    Parameters
    ----------
    y : array_like
        Wall-normal positions [m], 0 <= y <= H.
    t : float
        Time since the start [s], > 0.
    H, nu, U : float
        Height [m], kinematic viscosity [m^2/s], bulk velocity [m/s].
    n_terms : int
        Terms of the series.

    Returns
    -------
    ndarray
        u(y, t) [m/s].
    """
    y = np.asarray(y, dtype=float)
    eta = 2.0 * y / H - 1.0
    h = 0.5 * H
    lam = startup_eigenvalues(n_terms)
    u = 1.5 * U * (1.0 - eta**2)
    for l in lam:
        amp = 2.0 * U * math.cos(l) / math.sin(l) ** 2 * math.exp(-l * l * nu * t / h**2)
        if amp == 0.0:
            break
        u = u + amp * (np.cos(l * eta) - math.cos(l))
    return u
