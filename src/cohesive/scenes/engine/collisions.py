"""Collision processing of the scene engine (shared by the engine and the brute-force reference).

Collisions are processed by :mod:`cohesive.hardsphere` kernels with the
(e_m, J_c) of the configured provider (:func:`cohesive.providers.provider_outcome`,
whose :func:`cohesive.providers.provider_in_range` flag is recorded too);
agglomerating pairs are merged into one sphere of the summed volume at the
centre of mass (the sphere of the lower original id survives), or, with
``mati[MI_RIGID]``, two spheres become a rigid two-sphere body
(:mod:`.rigid`, :mod:`.rigid_collisions`).  Every collision is appended to
the record (:func:`record`, columns ``RF_*`` / ``RI_*``).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.hardsphere import AGGLOMERATED, collide_pair_kernel, collide_wall_kernel, kinetic_energy_kernel, merge_kernel
from cohesive.hardsphere.agglomerate import angular_momentum_about, centre_of_mass
from cohesive.physics.properties import reduced
from cohesive.providers.kernel import provider_in_range, provider_outcome
from cohesive.scenes.engine.layout import (
    MF_A, MF_EMFIX, MF_ESTAR, MF_EWALL, MF_F, MF_FWALL, MF_GAMMA, MI_EMFIX, MI_FLOAD, MI_KIND, MI_NOROT, MI_REFUSE,
    MI_RIGID, N_RF, N_RI, N_RX, RF_EM, RF_JC, RF_T, RF_VN, RF_VT, RI_AGG, RI_I, RI_INRANGE, RI_J,
)
from cohesive.scenes.engine.rigid import is_pair_body, place_survivor, separation
from cohesive.scenes.engine.rigid_collisions import body_contact, make_pair_body, process_body_wall, resolve_body_pair


@njit(cache=True)
def record(rec_f, rec_i, n_rec, t, vn, e_m, J_c, i, j, agg, inside, xf):
    """Append one collision (``inside``: in-range flag; ``xf``: the N_RX extras) to the
    record (grown by doubling); returns (rec_f, rec_i, n_rec)."""
    if n_rec == rec_f.shape[0]:
        cap = max(2 * rec_f.shape[0], 1024)
        nf = np.empty((cap, N_RF))
        ni = np.empty((cap, N_RI), dtype=np.int64)
        nf[:n_rec] = rec_f[:n_rec]
        ni[:n_rec] = rec_i[:n_rec]
        rec_f = nf
        rec_i = ni
    rec_f[n_rec, RF_T] = t
    rec_f[n_rec, RF_VN] = vn
    rec_f[n_rec, RF_EM] = e_m
    rec_f[n_rec, RF_JC] = J_c
    for k in range(N_RX):
        rec_f[n_rec, RF_VT + k] = xf[k]
    rec_i[n_rec, RI_I] = i
    rec_i[n_rec, RI_J] = j
    rec_i[n_rec, RI_AGG] = agg
    rec_i[n_rec, RI_INRANGE] = inside
    return rec_f, rec_i, n_rec + 1


@njit(cache=True)
def process_pair(a, b, t, x0, vel, omg, rad, mass, alive, lo, hi, periodic, matf, mati, ip, fp, bdy, ids):
    """Collide spheres a and b at time t of the step (state updated in place).

    The pair is ordered: a is the sphere of the lower original id (the
    separation is evaluated as x_a - x_b, and a survives a merge).  ``bdy``,
    ``ids``: the body table (by original id) and the slots' original ids; a
    pair with a two-sphere body takes the provider's inputs from
    :func:`.rigid_collisions.body_contact` and is resolved by
    :func:`.rigid_collisions.resolve_body_pair`.

    Returns
    -------
    vn, e_m, J_c : float
        Normal approach speed [m/s], restitution [-], cohesive impulse [kg m/s].
    inside : int
        1 if the provider's inputs lie in its fitted region, else 0.
    dead : int
        Index of the slot removed by a merge, -1 for a rebound, -2 if the
        provider failed (NaN outcome), -3 if it was out of range and the
        model refuses (mati[MI_REFUSE]); with -2 and -3 nothing changed.
    xf : ndarray, shape (N_RX,)
        Record extras: tangential speed [m/s], R* [m], m* [kg], kinetic-energy
        change of the collision and of the merge [J].
    """
    rigid = mati[MI_RIGID] != 0
    body = rigid and (is_pair_body(bdy, ids[a]) or is_pair_body(bdy, ids[b]))
    # one call site of the provider for spheres and bodies: its kernel (the
    # integrator for `direct`) is compiled into the engine once
    if body:
        vn, R_eff, m_eff, vt = body_contact(a, b, t, x0, vel, omg, rad, mass, lo, hi, periodic, bdy, ids)
    else:
        vn, R_eff, m_eff, vt = sphere_contact(a, b, t, x0, vel, rad, mass, lo, hi, periodic)
    xf = np.zeros(N_RX)
    E = matf[MF_ESTAR]
    gamma = matf[MF_GAMMA]
    A = matf[MF_A]
    inside = 1 if provider_in_range(mati[MI_KIND], ip, fp, R_eff, m_eff, E, gamma, A, vn) else 0
    if inside == 0 and mati[MI_REFUSE] != 0:
        return vn, math.nan, math.nan, inside, -3, xf  # refused: state untouched
    e_m, J_c, J_cc, J_cr = provider_outcome(mati[MI_KIND], ip, fp, R_eff, m_eff, E, gamma, A, vn)
    if e_m != e_m:
        return vn, e_m, J_c, inside, -2, xf  # the provider failed: state untouched
    if mati[MI_EMFIX] != 0:
        e_m = matf[MF_EMFIX]
    xf[0] = vt
    xf[1] = R_eff
    xf[2] = m_eff
    if body:
        dead, xf[3], xf[4] = resolve_body_pair(a, b, t, x0, vel, omg, rad, mass, alive, lo, hi, periodic,
                                               matf[MF_F], mati[MI_FLOAD], e_m, J_c, bdy, ids)
    else:
        dead, xf[3], xf[4] = resolve_sphere_pair(a, b, t, x0, vel, omg, rad, mass, alive, lo, hi, periodic,
                                                 matf, mati, e_m, J_c, bdy, ids)
    return vn, e_m, J_c, inside, dead, xf


@njit(cache=True)
def sphere_separation(a, b, t, x0, vel, lo, hi, periodic):
    """(separation x_a - x_b [m], its length [m], v_a - v_b [m/s]) of spheres a, b at time t."""
    d, dv = separation(x0, vel, a, b, t, lo, hi, periodic)
    dist = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
    return d, dist, dv


@njit(cache=True)
def sphere_contact(a, b, t, x0, vel, rad, mass, lo, hi, periodic):
    """Provider inputs of spheres a, b touching at time t: normal approach speed [m/s], R* [m],
    m* [kg] and the tangential relative speed of the centres [m/s]."""
    d, dist, dv = sphere_separation(a, b, t, x0, vel, lo, hi, periodic)
    vn = -(d[0] * dv[0] + d[1] * dv[1] + d[2] * dv[2]) / dist
    vt = math.sqrt(max(0.0, dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2] - vn * vn))
    return vn, reduced(rad[a], rad[b]), reduced(mass[a], mass[b]), vt


@njit(cache=True)
def resolve_sphere_pair(a, b, t, x0, vel, omg, rad, mass, alive, lo, hi, periodic, matf, mati, e_m, J_c, bdy, ids):
    """Apply the outcome (e_m [-], J_c [kg m/s]) to touching spheres a, b at time t (in place).

    Returns (dead slot or -1, kinetic-energy change of the collision [J] and of the merge [J]).
    """
    d, dist, dv = sphere_separation(a, b, t, x0, vel, lo, hi, periodic)
    xa = np.empty(3)
    xb = np.empty(3)
    for k in range(3):
        xa[k] = x0[a, k] + vel[a, k] * t
        xb[k] = xa[k] - d[k]
    ra = rad[a]
    rb = rad[b]
    ma = mass[a]
    mb = mass[b]
    norot = mati[MI_NOROT] != 0
    va = vel[a].copy()
    vb = vel[b].copy()
    wa = omg[a].copy()
    wb = omg[b].copy()
    ke0 = kinetic_energy_kernel(ma, ra, va, wa) + kinetic_energy_kernel(mb, rb, vb, wb)
    # a pair that overlaps (a merged sphere grown into a neighbour) gets no
    # tangential impulse: with lever arms r_a + r_b > |d| friction would not
    # conserve angular momentum
    f = matf[MF_F] if dist >= (ra + rb) * (1.0 - 1e-9) and not norot else 0.0
    va_n, wa_n, vb_n, wb_n, regime = collide_pair_kernel(
        xa, va, wa, ra, ma, xb, vb, wb, rb, mb, e_m, f, J_c, mati[MI_FLOAD]
    )
    if norot and regime != AGGLOMERATED:
        wa_n[:] = 0.0
        wb_n[:] = 0.0
    ke1 = kinetic_energy_kernel(ma, ra, va_n, wa_n) + kinetic_energy_kernel(mb, rb, vb_n, wb_n)
    if regime == AGGLOMERATED and mati[MI_RIGID] != 0:
        xc, vc = centre_of_mass(xa, va, ma, xb, vb, mb)
        L = angular_momentum_about(xc, xa, va, wa, ra, ma, xb, vb, wb, rb, mb, vc)
        make_pair_body(a, b, t, xa, xb, xc, vc, L, x0, vel, omg, rad, mass, alive, bdy, ids)
        return b, ke1 - ke0, 0.0  # no merge: its energy change is 0
    if regime == AGGLOMERATED:
        return b, ke1 - ke0, merge_pair(a, b, t, xa, va, wa, xb, vb, wb, ke1, norot, x0, vel, omg, rad, mass, alive)
    for k in range(3):
        vel[a, k] = va_n[k]
        vel[b, k] = vb_n[k]
        omg[a, k] = wa_n[k]
        omg[b, k] = wb_n[k]
        x0[a, k] = xa[k] - va_n[k] * t
        x0[b, k] = xb[k] - vb_n[k] * t
    return -1, ke1 - ke0, 0.0


@njit(cache=True)
def merge_pair(a, b, t, xa, va, wa, xb, vb, wb, ke1, norot, x0, vel, omg, rad, mass, alive):
    """Replace spheres a and b (at xa, xb with the pre-collision va, wa, vb, wb at time t)
    by :func:`cohesive.hardsphere.merge_kernel`'s sphere in slot a; b is removed.

    Returns the kinetic-energy change of the merge [J] from ke1 (the rigid two-sphere body's).
    """
    xc, vc, wc, rc, mc = merge_kernel(xa, va, wa, rad[a], mass[a], xb, vb, wb, rad[b], mass[b])
    if norot:
        wc[:] = 0.0
    dke = kinetic_energy_kernel(mc, rc, vc, wc) - ke1
    place_survivor(a, b, t, xc, vc, wc, rc, mc, x0, vel, omg, rad, mass, alive)
    return dke


@njit(cache=True)
def process_wall(i, wall, t, x0, vel, omg, rad, mass, matf, mati, bdy, ids):
    """Standard hard-sphere wall collision of sphere i at time t (in place).

    Returns the normal approach speed [m/s] and the record extras (as
    :func:`process_pair`, with R* = r, m* = m).  A two-sphere body goes to
    :func:`.rigid_collisions.process_body_wall`.
    """
    if mati[MI_RIGID] != 0 and is_pair_body(bdy, ids[i]):
        return process_body_wall(i, wall, t, x0, vel, omg, rad, mass, matf, mati, bdy, ids)
    ax = int(wall[0])
    s = wall[2]
    n = np.zeros(3)
    n[ax] = -s  # from the particle into the wall
    xi = np.empty(3)
    for k in range(3):
        xi[k] = x0[i, k] + vel[i, k] * t
    v = vel[i].copy()
    w = omg[i].copy()
    vn = v[ax] * n[ax]
    norot = mati[MI_NOROT] != 0
    v_n, w_n, regime = collide_wall_kernel(
        v, w, rad[i], mass[i], n, matf[MF_EWALL], 0.0 if norot else matf[MF_FWALL], 0.0, 0.0, mati[MI_FLOAD]
    )
    if norot:
        w_n[:] = 0.0
    xf = np.zeros(N_RX)
    xf[0] = math.sqrt(max(0.0, v[0] * v[0] + v[1] * v[1] + v[2] * v[2] - vn * vn))
    xf[1] = rad[i]
    xf[2] = mass[i]
    xf[3] = kinetic_energy_kernel(mass[i], rad[i], v_n, w_n) - kinetic_energy_kernel(mass[i], rad[i], v, w)
    for k in range(3):
        vel[i, k] = v_n[k]
        omg[i, k] = w_n[k]
        x0[i, k] = xi[k] - v_n[k] * t
    return vn, xf


