"""Independent references and input generators for the hard-sphere tests.

The textbook formulas are the standard hard-sphere model in the closed form
of Crowe, Schwarzkopf, Sommerfeld & Tsuji, *Multiphase Flows with Droplets
and Particles* (2nd ed., 2012, section 5.x), written out here component by
component, without the package's kernels, so that a sign or factor slip in
either shows up.
"""
from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

RHO = 1000.0  # [kg/m^3], the paper's particles


def sphere_mass(r, rho=RHO):
    return 4.0 / 3.0 * np.pi * rho * r**3


def textbook_pair(v1, w1, r1, m1, v2, w2, r2, m2, n, e, f):
    """Standard (non-cohesive) particle-particle hard-sphere model (CST 2012).

    n points from particle 1 to particle 2.  Returns (v1, w1, v2, w2, sliding).
    """
    v1, w1, v2, w2, n = (np.asarray(a, float) for a in (v1, w1, v2, w2, n))
    G0 = v1 - v2
    un = n @ G0
    Gct = G0 - un * n + r1 * np.cross(w1, n) + r2 * np.cross(w2, n)
    s = np.linalg.norm(Gct)
    t = Gct / s if s > 0 else np.zeros(3)
    M = m1 + m2
    # CST's criterion: sliding throughout iff n.G0/|G_ct0| < 2/(7 f (1 + e))
    sliding = s > 0 and (f == 0 or un / s < 2.0 / (7.0 * f * (1.0 + e)))
    if sliding:
        v1n = v1 - (n + f * t) * un * (1 + e) * m2 / M
        v2n = v2 + (n + f * t) * un * (1 + e) * m1 / M
        w1n = w1 - 5.0 / (2.0 * r1) * un * np.cross(n, t) * f * (1 + e) * m2 / M
        w2n = w2 - 5.0 / (2.0 * r2) * un * np.cross(n, t) * f * (1 + e) * m1 / M
        return v1n, w1n, v2n, w2n, True
    v1n = v1 - ((1 + e) * un * n + 2.0 / 7.0 * s * t) * m2 / M
    v2n = v2 + ((1 + e) * un * n + 2.0 / 7.0 * s * t) * m1 / M
    w1n = w1 - 5.0 / (7.0 * r1) * s * np.cross(n, t) * m2 / M
    w2n = w2 - 5.0 / (7.0 * r2) * s * np.cross(n, t) * m1 / M
    return v1n, w1n, v2n, w2n, False


def textbook_wall(v, w, r, e, f):
    """Standard particle-wall hard-sphere model (CST 2012), y axis out of the
    wall, wall below the particle (v_y < 0 on approach).

    Returns (v, w, sliding).
    """
    vx, vy, vz = v
    wx, wy, wz = w
    cx, cz = vx + r * wz, vz - r * wx  # slip velocity of the contact point
    c = np.hypot(cx, cz)
    if c <= 3.5 * f * (1 + e) * abs(vy):
        # cases I/II: sliding stops
        vx2 = 5.0 / 7.0 * (vx - 0.4 * r * wz)
        vz2 = 5.0 / 7.0 * (vz + 0.4 * r * wx)
        return np.array([vx2, -e * vy, vz2]), np.array([vz2 / r, wy, -vx2 / r]), False
    ex, ez = cx / c, cz / c
    vx2 = vx + ex * f * (1 + e) * vy
    vz2 = vz + ez * f * (1 + e) * vy
    wx2 = wx - 2.5 / r * ez * f * (1 + e) * vy
    wz2 = wz + 2.5 / r * ex * f * (1 + e) * vy
    return np.array([vx2, -e * vy, vz2]), np.array([wx2, wy, wz2]), True


def kinetic_energy(vs, ws, rs, ms):
    return sum(0.5 * m * (v @ v) + 0.2 * m * r * r * (w @ w) for v, w, r, m in zip(vs, ws, rs, ms))


def angular_momentum(p, xs, vs, ws, rs, ms):
    return sum(m * np.cross(x - p, v) + 0.4 * m * r * r * w for x, v, w, r, m in zip(xs, vs, ws, rs, ms))


# --------------------------------------------------------------------------
# hypothesis strategies
# --------------------------------------------------------------------------
finite = dict(allow_nan=False, allow_infinity=False)


def hs_settings(max_examples):
    """Hypothesis settings of these tests: the pair generator draws ~20
    floats, which trips the large-base-example health check by design."""
    return settings(max_examples=max_examples, deadline=None,
                    suppress_health_check=[HealthCheck.large_base_example, HealthCheck.too_slow])


@st.composite
def unit_vectors(draw):
    c = draw(st.floats(-1.0, 1.0))
    phi = draw(st.floats(0.0, 2.0 * np.pi))
    s = np.sqrt(max(0.0, 1.0 - c * c))
    return np.array([s * np.cos(phi), s * np.sin(phi), c])


@st.composite
def vectors(draw, scale):
    f = st.floats(-scale, scale, **finite)
    return np.array(draw(st.tuples(f, f, f)))


@st.composite
def pairs(draw):
    """Two touching, approaching spheres: dict of the collide_pair arguments
    (without e_m, f, J_c) plus n and u = n.G0."""
    r1 = draw(st.floats(1e-4, 1e-2))
    r2 = r1 * draw(st.floats(0.2, 5.0))
    rho2 = RHO * draw(st.floats(0.3, 3.0))
    m1, m2 = sphere_mass(r1), sphere_mass(r2, rho2)
    n = draw(unit_vectors())
    x1 = draw(vectors(0.1))
    x2 = x1 + (r1 + r2) * n
    u = draw(st.floats(1e-3, 2.0))
    v2 = draw(vectors(1.0))
    tang = draw(vectors(1.0))
    tang = tang - (tang @ n) * n
    v1 = v2 + u * n + tang
    w1 = draw(vectors(1.0)) / r1
    w2 = draw(vectors(1.0)) / r2
    return dict(x1=x1, v1=v1, w1=w1, r1=r1, m1=m1, x2=x2, v2=v2, w2=w2, r2=r2, m2=m2), n, u
