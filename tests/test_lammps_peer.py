"""LAMMPS ``pair_style granular`` (jkr) as an independent peer (docs/model.md §9).

Two identical ice spheres (docs/model.md §8: r = 5 mm, rho = 1000 kg/m^3,
E = 7 GPa, nu = 0.25) collide head-on in LAMMPS (``tests/peer``).  The
clean comparisons of docs/model.md §9 are

(a) gamma = 0 with viscoelastic damping, eta_n0 = 2 A E*/m*;
(b) gamma = 0.37 J/m^2 without damping (eta_n0 = 0);

plus the exact limits the harness must reproduce on its own (Hertz;
undamped JKR by quadrature, ``tests/peer/jkr_exact.py``).

Tolerances come from LAMMPS's own time-step error.  Each case runs at dt =
t_H/8000 and dt/2, each at four contact-start phases (where in a step the
contact begins); the peer value is the dt/2 phase mean and its error
estimate is max(|mean(dt/2) - mean(dt)|, half the phase range at dt/2)
(:func:`lammps_runner.run_pair`).  Measured behaviour (see the runner):

* undamped Hertz: second order (no force jump at the events);
* JKR: first order and phase-dependent -- the force jumps to -8/3 pi gamma
  R* at contact start and from -3 pi gamma R* to 0 at the break, and LAMMPS
  resolves both events only to the step;
* damped: first order -- velocity Verlet evaluates the damping force with
  the half-step velocity.

Every comparison asserts agreement within 2x that estimate (plus a
round-off floor), and also that the estimate is small against the
physical effect tested, so a loose tolerance cannot hide a wrong law.
"""
from __future__ import annotations

import math
import subprocess
import sys
from functools import lru_cache
from pathlib import Path

import pytest
from scipy.integrate import quad

sys.path.insert(0, str(Path(__file__).resolve().parent / "peer"))

import jkr_exact  # noqa: E402
import lammps_runner  # noqa: E402

from cohesive.physics import hertz, jkr  # noqa: E402

from cohesive import integrator  # noqa: E402

LMP = lammps_runner.find_lammps()

#: docs/model.md §8 ice particles: r [m], rho [kg/m^3], E [Pa], nu [-]
ICE = dict(r=5e-3, rho=1000.0, E=7e9, nu=0.25)
GAMMA = 0.37  # J/m^2

#: name -> (gamma [J/m^2], A [s], v0 [m/s])
CASES = {
    "hertz": (0.0, 0.0, 0.1),
    "damped-weak": (0.0, 1e-6, 0.1),     # (a), e ~ 0.935
    "damped-strong": (0.0, 1e-5, 0.5),   # (a), e ~ 0.41
    "adhesive-slow": (GAMMA, 0.0, 0.01),  # (b), e ~ 0.9885 (v_c = 1.5 mm/s)
    "adhesive-fast": (GAMMA, 0.0, 0.1),   # (b), e ~ 0.99989
}
DAMPED = ("damped-weak", "damped-strong")
ADHESIVE = ("adhesive-slow", "adhesive-fast")
#: agreement asserted within this multiple of LAMMPS's dt-error estimate
K_TOL = 2.0


def needs_lammps():
    if LMP is None:
        pytest.skip("LAMMPS (lmp) not found: apt-get install lammps")


@lru_cache(maxsize=None)
def peer(name):
    """LAMMPS PeerEstimate of case ``name`` (cached per test process)."""
    needs_lammps()
    gamma, A, v0 = CASES[name]
    return lammps_runner.run_pair(ICE["r"], ICE["rho"], ICE["E"], ICE["nu"], gamma, A, v0)


def pair():
    """(R* [m], m* [kg], E* [Pa]) of two ice spheres."""
    p = lammps_runner.pair_parameters(ICE["r"], ICE["rho"], ICE["E"], ICE["nu"], 0.0, 0.0)
    return p["R_eff"], p["m_eff"], p["E_eff"]


def assert_close(name, key, got, want, err, floor):
    """|got - want| <= K_TOL err + floor, with the numbers in the message."""
    diff = abs(got - want)
    assert diff <= K_TOL * err + floor, (
        f"{name} {key}: LAMMPS {got!r} vs {want!r}: |diff| = {diff:.3e} > "
        f"{K_TOL} x dt-error estimate {err:.3e} + {floor:.1e}")


# --------------------------------------------------------------------------
# the harness itself
# --------------------------------------------------------------------------
@pytest.mark.lammps
def test_build_has_the_styles_used():
    """pair_style granular and fix nve/sphere are in this LAMMPS build."""
    needs_lammps()
    out = subprocess.run([LMP, "-h"], capture_output=True, text=True, timeout=60).stdout
    styles = out.split()
    assert "granular" in styles
    assert "nve/sphere" in styles


@pytest.mark.lammps
@pytest.mark.parametrize("name", list(CASES))
def test_lammps_forces_follow_our_laws(name):
    """Every force LAMMPS applied is F_el + 2 A E* a d(delta)/dt of our parameters.

    This pins the parameter mapping: E* = E/(2(1 - nu^2)), cohesion = gamma
    (per surface), eta_n0 = 2 A E*/m*, with the damping evaluated at
    LAMMPS's half-step velocity.  The impulse LAMMPS delivered equals
    m* v0 (1 + e) (velocity Verlet conserves momentum exactly).
    """
    pe = peer(name)
    _, m, _ = pair()
    v0 = CASES[name][2]
    for run in pe.fine_runs + pe.coarse_runs:
        assert run.max_force_mismatch < 1e-8, run
        assert run.impulse == pytest.approx(m * v0 * (1.0 + run.e), rel=1e-10)
        assert run.mass == pytest.approx(4.0 / 3.0 * math.pi * ICE["rho"] * ICE["r"] ** 3, rel=1e-14)


@pytest.mark.lammps
def test_hertz_limit():
    """gamma = 0, A = 0: e = 1, t_col = t_H, delta_max = delta_H (second-order LAMMPS error)."""
    pe = peer("hertz")
    R, m, E = pair()
    v0 = CASES["hertz"][2]
    t_H = hertz.contact_time(R, m, E, v0)
    d_H = hertz.max_overlap(R, m, E, v0)
    assert_close("hertz", "e", pe.value["e"], 1.0, pe.error["e"], 1e-13)
    assert_close("hertz", "t_col", pe.value["t_col"], t_H, pe.error["t_col"], 1e-12 * t_H)
    assert_close("hertz", "delta_max", pe.value["delta_max"], d_H, pe.error["delta_max"], 1e-12 * d_H)
    assert pe.value["J_c"] == 0.0
    # a sharp check: LAMMPS at dt = t_H/16000 is within 1e-7 of t_H
    assert pe.error["t_col"] < 1e-7 * t_H


def test_exact_reference_limits():
    """The quadrature reference: W as the brief's quad of |F_el|, Hertz as gamma -> 0."""
    R, m, E = pair()
    ex = jkr_exact.exact_collision(R, m, E, GAMMA, 0.1)
    a_c = jkr.pull_off_radius(R, E, GAMMA)
    a_1 = jkr.contact_onset_radius(R, E, GAMMA)
    W, _ = quad(lambda a: -jkr.elastic_force(a, R, E, GAMMA) * jkr.overlap_slope(a, R, E, GAMMA),
                a_c, a_1, epsabs=0.0, epsrel=1e-13)
    assert ex.W == pytest.approx(W, rel=1e-12)
    assert ex.e == pytest.approx(math.sqrt(1.0 - 2.0 * W / (m * 0.1**2)), rel=1e-14)
    assert ex.delta_max == pytest.approx(jkr.overlap(ex.a_max, R, E, GAMMA), rel=1e-14)
    tiny = jkr_exact.exact_collision(R, m, E, 1e-12, 0.1)
    assert tiny.t_col == pytest.approx(hertz.contact_time(R, m, E, 0.1), rel=1e-9)
    assert tiny.delta_max == pytest.approx(hertz.max_overlap(R, m, E, 0.1), rel=1e-9)
    # W ~ gamma^(5/3) R*^(4/3) E*^(-2/3) (docs/model.md §5)
    W2 = jkr_exact.exact_collision(2 * R, m, E, 2 * GAMMA, 0.1).W
    assert W2 / ex.W == pytest.approx(2.0 ** (5.0 / 3.0 + 4.0 / 3.0), rel=1e-10)
    # below the sticking speed the pair is stuck
    stuck = jkr_exact.exact_collision(R, m, E, GAMMA, 0.5 * ex.v_c)
    assert stuck.e == 0.0 and math.isinf(stuck.t_col)


@pytest.mark.lammps
@pytest.mark.parametrize("name", ADHESIVE)
def test_adhesive_undamped_vs_exact(name):
    """gamma > 0, A = 0: LAMMPS jkr vs the exact collision (e = sqrt(1 - v_c^2/v0^2) etc.)."""
    pe = peer(name)
    R, m, E = pair()
    gamma, _, v0 = CASES[name]
    ex = jkr_exact.exact_collision(R, m, E, gamma, v0)
    for key in lammps_runner.PEER_OUTPUTS:
        want = getattr(ex, key)
        assert_close(name, key, pe.value[key], want, pe.error[key], 1e-12 * abs(want))
    # the comparison resolves the adhesive loss 1 - e to a few per cent
    # (0.3 % at v0 = 0.01 m/s, 1.4 % at 0.1 m/s)
    assert K_TOL * pe.error["e"] < 0.03 * (1.0 - ex.e)


# --------------------------------------------------------------------------
# LAMMPS vs cohesive.integrator.collide
# --------------------------------------------------------------------------
def collide(name):
    """Our integrator on case ``name`` (default options)."""
    R, m, E = pair()
    gamma, A, v0 = CASES[name]
    res = integrator.collide(R, m, E, gamma, A, v0)
    assert res.status == 0, res
    return res


@pytest.mark.lammps
@pytest.mark.parametrize("name", DAMPED)
def test_damped_hertz_vs_integrator(name):
    """(a) gamma = 0, viscoelastic damping: e, t_col, delta_max agree within LAMMPS's dt error."""
    pe = peer(name)
    ours = collide(name)
    for key in ("e", "t_col", "delta_max"):
        want = getattr(ours, key)
        assert_close(name, key, pe.value[key], want, pe.error[key], 1e-9 * abs(want))
    assert ours.J_c == 0.0
    # The damped error is first order with a clean constant (the half-step
    # velocity lag), so Richardson extrapolation 2 L(dt/2) - L(dt) removes
    # it: what remains must be far below the raw dt error.
    for key in ("e", "t_col", "delta_max"):
        want = getattr(ours, key)
        extrapolated = 2.0 * pe.value[key] - pe.coarse[key]
        assert abs(extrapolated - want) <= 0.3 * pe.error[key] + 1e-9 * abs(want), (
            f"{name} {key}: extrapolated LAMMPS {extrapolated!r} vs ours {want!r}, dt error {pe.error[key]:.3e}")
    # the tolerance resolves the viscoelastic loss 1 - e to better than 1e-3
    assert K_TOL * pe.error["e"] < 1e-3 * (1.0 - ours.e)


@pytest.mark.lammps
@pytest.mark.parametrize("name", ADHESIVE)
def test_adhesive_undamped_vs_integrator(name):
    """(b) gamma = 0.37 J/m^2, no damping: e, t_col, delta_max, J_c within LAMMPS's dt error."""
    pe = peer(name)
    ours = collide(name)
    for key in lammps_runner.PEER_OUTPUTS:
        want = getattr(ours, key)
        assert_close(name, key, pe.value[key], want, pe.error[key], 1e-9 * abs(want))
    assert K_TOL * pe.error["e"] < 0.03 * (1.0 - ours.e)
