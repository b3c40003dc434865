"""Channel flow and drag: Poiseuille limit, analytic start-up transient,
Stokes relaxation, Schiller-Naumann relaxation, stability for any step."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp, trapezoid

from cohesive.scenes import engine
from cohesive.scenes.fluid import (
    bulk_velocity, channel_step, poiseuille, spin_up, startup_constant_flux, startup_eigenvalues, unit_forcing_response,
)
from cohesive.scenes.system import ChannelFluid

H, NU, U = 0.64, 1e-5, 0.015625


def test_eigenvalues_solve_tan_l_equals_l():
    lam = startup_eigenvalues(20)
    np.testing.assert_allclose(np.tan(lam), lam, rtol=1e-9)
    assert lam[0] == pytest.approx(4.493409457909064, rel=1e-12)
    assert np.all(np.diff(lam) > math.pi * 0.9)


def test_series_is_a_plug_at_start_and_holds_the_flow_rate():
    y = np.linspace(0.0, H, 4001)
    for t in (50.0, 500.0, 2000.0):
        u = startup_constant_flux(y, t, H, NU, U)
        assert trapezoid(u, y) / H == pytest.approx(U, rel=1e-6)  # scipy: np.trapezoid needs NumPy >= 2.0
    # early: a flat core between Stokes layers of displacement thickness
    # 2 sqrt(nu t/pi) (Stokes' first problem), which the core speeds up to
    # hold the flow rate: u_core = U/(1 - 4 sqrt(nu t/pi)/H)
    t = 10.0
    u = startup_constant_flux(y, t, H, NU, U)
    core = (y > 0.2) & (y < 0.44)
    u_core = U / (1.0 - 4.0 * math.sqrt(NU * t / math.pi) / H)
    assert np.ptp(u[core]) < 1e-6 * U
    assert u[core].mean() == pytest.approx(u_core, rel=1e-3)
    # late: Poiseuille
    u = startup_constant_flux(y, 1e5, H, NU, U)
    np.testing.assert_allclose(u, poiseuille(y, H, U), atol=1e-10 * U)


def solve(nf, dt, t):
    u = np.zeros(nf + 1)
    G = spin_up(u, int(round(t / dt)), dt, H, NU, U)
    return np.linspace(0.0, H, nf + 1), u, G


def test_discrete_start_up_matches_the_series_at_2000_s_and_converges():
    errs = []
    for nf, dt in ((32, 2.0), (64, 1.0), (128, 0.5)):
        y, u, _ = solve(nf, dt, 2000.0)
        assert bulk_velocity(u) == pytest.approx(U, rel=1e-12)
        errs.append(np.abs(u - startup_constant_flux(y, 2000.0, H, NU, U)).max() / U)
    assert errs[-1] < 1e-4
    # first order in dt with dt ~ dy: the error at least halves per refinement
    assert errs[0] / errs[1] > 2.0 and errs[1] / errs[2] > 2.0
    # and the transient is still visible at 2000 s (the check is not trivial)
    y, u, _ = solve(128, 0.5, 2000.0)
    assert np.abs(u - poiseuille(y, H, U)).max() / U > 5e-3


def test_channel_converges_to_poiseuille_and_its_pressure_gradient():
    y, u, G = solve(64, 50.0, 2e5)
    np.testing.assert_allclose(u, poiseuille(y, H, U), atol=2e-3 * U)
    assert G == pytest.approx(12.0 * NU * U / H**2, rel=2e-3)


def drag_setup(u_fluid, v0, radius=5e-3, rho_p=1000.0, rho_f=1.0, nu=1e-5):
    fl = ChannelFluid(H=1.0, nu=nu, rho=rho_f, U_bulk=u_fluid, Lx=1.0, Lz=1.0, n_cells=8).array()
    u = np.full(9, u_fluid)
    pos = np.array([[0.5, 0.5, 0.5]])
    vel = np.array([[v0, 0.0, 0.0]])
    rad = np.array([radius])
    mass = np.array([4.0 / 3.0 * math.pi * rho_p * radius**3])
    return fl, u, pos, vel, rad, mass


def kick(fl, u, pos, vel, rad, mass, h, n):
    src = np.zeros(u.shape[0])
    alive = np.ones(1, dtype=bool)
    g = np.zeros(3)
    out = [vel[0, 0]]
    for _ in range(n):
        engine.drag_kick(h, pos, vel, rad, mass, alive, u, fl, g, src)
        out.append(vel[0, 0])
    return np.array(out), src


def test_stokes_limit_relaxes_exponentially():
    # Re = |u - v| d/nu ~ 1e-11: Schiller-Naumann is Stokes drag (to 1e-8)
    uf = 1e-14
    fl, u, pos, vel, rad, mass = drag_setup(uf, 0.0)
    tau = 1000.0 * (2 * 5e-3) ** 2 / (18.0 * 1.0 * 1e-5)
    h = 0.37 * tau
    v, _ = kick(fl, u, pos, vel, rad, mass, h, 20)
    t = h * np.arange(21)
    np.testing.assert_allclose(v, uf * (1.0 - np.exp(-t / tau)), rtol=1e-6, atol=0)


def test_schiller_naumann_relaxation_matches_the_ode():
    uf, v0 = 0.0, 0.2  # Re ~ 200 at the start
    fl, u, pos, vel, rad, mass = drag_setup(uf, v0)
    d, mu = 1e-2, 1e-5
    m = mass[0]

    def rhs(t, v):
        Re = abs(uf - v[0]) * d / 1e-5
        return [3 * math.pi * mu * d * (1 + 0.15 * Re**0.687) * (uf - v[0]) / m]

    T = 300.0
    ref = solve_ivp(rhs, (0, T), [v0], rtol=1e-11, atol=1e-14, dense_output=True)
    errs = []
    for n in (30, 60, 120):
        v, _ = kick(*drag_setup(uf, v0), T / n, n)
        errs.append(abs(v[-1] - ref.sol(T)[0]) / v0)
    assert errs[-1] < 2e-3
    assert 1.7 < errs[0] / errs[1] < 2.3 and 1.7 < errs[1] / errs[2] < 2.3  # first order (frozen C_D)


def test_drag_is_stable_and_monotone_for_any_step():
    fl, u, pos, vel, rad, mass = drag_setup(0.01, 0.5)
    v, _ = kick(fl, u, pos, vel, rad, mass, 1e6, 3)
    assert np.all(np.diff(v) <= 0) and np.all(v >= 0.01 - 1e-15)
    assert v[-1] == pytest.approx(0.01, rel=1e-12)


def test_drag_reaction_balances_particle_momentum():
    fl, u, pos, vel, rad, mass = drag_setup(0.0, 0.1)
    v, src = kick(fl, u, pos, vel, rad, mass, 10.0, 5)
    assert src.sum() == pytest.approx(-mass[0] * (v[-1] - v[0]), rel=1e-12)


def test_uniform_source_is_absorbed_by_the_pressure_gradient():
    """At a fixed flow rate a uniform body force only changes G."""
    nf, dt, H = 32, 1.0, 0.64
    e = unit_forcing_response(nf, H, 1e-5, dt)
    u1 = np.linspace(0, 1, nf + 1) * (1 - np.linspace(0, 1, nf + 1)) * 0.09
    u2 = u1.copy()
    vol = 1.0 * 0.2 * 0.3 * H / nf
    src = np.full(nf + 1, 1e-7 * vol * dt)  # 1e-7 m/s^2 everywhere
    G1 = channel_step(u1, np.zeros(nf + 1), e, H, 1e-5, 1.0, 0.015, 0.2, 0.3, dt)
    G2 = channel_step(u2, src, e, H, 1e-5, 1.0, 0.015, 0.2, 0.3, dt)
    np.testing.assert_allclose(u2, u1, rtol=0, atol=1e-15)
    assert G2 == pytest.approx(G1 - 1e-7, rel=1e-9)
