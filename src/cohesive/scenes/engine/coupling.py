"""Fluid and body-force coupling of the scene engine.

Strang splitting: drag half-kick - ballistic step with collisions - drag
half-kick, then one implicit step of the 1-D channel flow
(:mod:`cohesive.scenes.fluid`).  The drag kick is the exact exponential
relaxation over the half step with the Schiller-Naumann drag coefficient
frozen at its start, stable for any step.  Without a fluid, a body
acceleration g is applied as two half kicks.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.scenes.engine.layout import FL_H, FL_LX, FL_LZ, FL_NU, FL_RHO, FL_TWOWAY, FL_UBULK, N_BD
from cohesive.scenes.engine.rigid import drag_diameter
from cohesive.scenes.fluid import channel_step


@njit(cache=True)
def drag_kick(h, pos, vel, rad, mass, alive, u, fluid, g, src):
    """:func:`drag_kick_ordered` over the slots in index order (spheres only)."""
    drag_kick_ordered(h, np.arange(pos.shape[0]), pos, vel, rad, mass, alive, np.zeros((pos.shape[0], N_BD)),
                      u, fluid, g, src)


@njit(cache=True)
def drag_kick_ordered(h, order, pos, vel, rad, mass, alive, bdy, u, fluid, g, src):
    """Exact exponential drag (+ body acceleration) update over h [s].

    dv/dt = (u_f - v)/tau + g with the Schiller-Naumann relaxation time
    tau = m/(3 pi mu d (1 + 0.15 Re^0.687)), Re = |u_f - v| d/nu, frozen at
    the start of the kick.  The fluid velocity is (u(y), 0, 0), u linear
    between the nodes y_k = k H/nf.  The x-momentum the drag gives the
    particles is subtracted from ``src`` [kg m/s per node] (two-way coupling),
    summed over the slots in the order ``order`` (the engine passes the slots
    in original-id order, so the sums do not depend on the storage order).
    A two-sphere body (``bdy``, by original id) is dragged at its centre of
    mass with the doublet's orientation-averaged Stokes resistance
    (:func:`cohesive.scenes.engine.rigid.drag_diameter`); no drag torque acts
    (as on the spheres).
    """
    H = fluid[FL_H]
    nu = fluid[FL_NU]
    mu = fluid[FL_RHO] * nu
    nf = u.shape[0] - 1
    dy = H / nf
    for q in range(order.shape[0]):
        i = order[q]
        if not alive[i]:
            continue
        s = pos[i, 1] / dy
        k = int(math.floor(s))
        if k < 0:
            k = 0
        elif k > nf - 1:
            k = nf - 1
        wgt = s - k
        if wgt < 0.0:
            wgt = 0.0
        elif wgt > 1.0:
            wgt = 1.0
        uf = (1.0 - wgt) * u[k] + wgt * u[k + 1]
        d = drag_diameter(bdy, q, rad[i])
        r0 = uf - vel[i, 0]
        r1 = -vel[i, 1]
        r2 = -vel[i, 2]
        Re = math.sqrt(r0 * r0 + r1 * r1 + r2 * r2) * d / nu
        fc = 1.0 + 0.15 * Re ** 0.687
        tau = mass[i] / (3.0 * math.pi * mu * d * fc)
        decay = math.exp(-h / tau)
        px = 0.0
        for ax in range(3):
            ufa = uf if ax == 0 else 0.0
            target = ufa + g[ax] * tau
            vnew = target + (vel[i, ax] - target) * decay
            if ax == 0:
                px = mass[i] * (vnew - vel[i, 0] - g[0] * h)
            vel[i, ax] = vnew
        src[k] -= (1.0 - wgt) * px
        src[k + 1] -= wgt * px


@njit(cache=True)
def body_kick(h, vel, alive, g):
    """v += h g for the live particles (body acceleration g [m/s^2] over h [s])."""
    for i in range(vel.shape[0]):
        if alive[i]:
            for ax in range(3):
                vel[i, ax] += h * g[ax]


@njit(cache=True)
def first_half(dt, order, pos, vel, rad, mass, alive, bdy, u, fluid, g, src, fluid_on, has_g):
    """Coupling before the ballistic part of a step of dt [s] (clears the drag source;
    ``order``: the slots in original-id order)."""
    if fluid_on:
        src[:] = 0.0
        drag_kick_ordered(0.5 * dt, order, pos, vel, rad, mass, alive, bdy, u, fluid, g, src)
    elif has_g:
        body_kick(0.5 * dt, vel, alive, g)


@njit(cache=True)
def second_half(dt, order, pos, vel, rad, mass, alive, bdy, u, fluid, g, src, e_resp, fluid_on, has_g):
    """Coupling after the ballistic part: second drag half-kick and the fluid step."""
    if fluid_on:
        drag_kick_ordered(0.5 * dt, order, pos, vel, rad, mass, alive, bdy, u, fluid, g, src)
        if fluid[FL_TWOWAY] == 0.0:
            src[:] = 0.0
        channel_step(u, src, e_resp, fluid[FL_H], fluid[FL_NU], fluid[FL_RHO], fluid[FL_UBULK],
                     fluid[FL_LX], fluid[FL_LZ], dt)
    elif has_g:
        body_kick(0.5 * dt, vel, alive, g)
