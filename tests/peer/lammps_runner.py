"""Run LAMMPS ``pair_style granular`` on one head-on JKR collision.

An independent peer for :mod:`cohesive.integrator` (docs/model.md §9).  The
input template ``lammps/two_sphere.in`` beside this file describes two
identical free spheres approaching head-on at relative speed v0, with the
``jkr`` normal model (or ``hertz/material`` at gamma = 0, see
:func:`run_collision`), ``damping viscoelastic``, a zero tangential model
``linear_history 0 0 0`` and velocity Verlet (``fix nve/sphere``).

Parameter mapping (identical spheres of radius r, density rho)::

    R*   = r/2                        [m]
    m*   = m/2, m = (4/3) pi rho r^3  [kg]
    E*   = E/(2 (1 - nu^2))           [Pa]   (LAMMPS mixes E, nu like this)
    LAMMPS cohesion = gamma           [J/m^2] (per surface; pull-off 3 pi gamma R*)
    LAMMPS eta_n0   = 2 A E*/m*       [1/(m s)] (viscoelastic damping
                                        eta_n0 m* a d(delta)/dt; equals our
                                        A dF_el/dt only at gamma = 0)

Contact in LAMMPS's ``jkr`` (``PairGranular::compute``): a pair that is not
touching starts touching once the centre distance is below r1 + r2
(delta > 0); a touching pair stays in contact while delta > delta_c, the
pull-off overlap a^2/R* - 2 sqrt(pi gamma a/E*) at a = (9 pi gamma R*^2/
(4 E*))^(1/3), i.e. delta_c of docs/model.md §2.  The touch flag is
evaluated at the force calls, so both events are resolved only to the
step: the outcome has a first-order time-step error, which
:func:`run_pair` estimates by repeating the run at dt/2 and at several
contact-start phases.  With damping there is a second first-order error:
velocity Verlet evaluates the velocity-dependent force with the half-step
velocity (x_n - x_(n-1))/dt.
"""
from __future__ import annotations

import math
import os
import shutil
import subprocess
import tempfile
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cohesive.physics import hertz, jkr
from cohesive.physics.properties import identical_pair

#: the input template
TEMPLATE = Path(__file__).resolve().parent / "lammps" / "two_sphere.in"
#: executable names tried, in order
EXECUTABLE_NAMES = ("lmp", "lmp_serial", "lmp_mpi", "lammps")


def find_lammps() -> str | None:
    """Path of a LAMMPS executable, or None.

    ``$LAMMPS_EXECUTABLE`` wins if set; otherwise the first of
    :data:`EXECUTABLE_NAMES` found on ``PATH``.
    """
    env = os.environ.get("LAMMPS_EXECUTABLE")
    if env:
        return shutil.which(env) or (env if os.access(env, os.X_OK) else None)
    for name in EXECUTABLE_NAMES:
        path = shutil.which(name)
        if path:
            return path
    return None


def lammps_version(executable: str) -> str:
    """The version line LAMMPS prints for ``-h`` (e.g. '29 Sep 2021 - Update 2')."""
    out = subprocess.run([executable, "-h"], capture_output=True, text=True, timeout=60).stdout
    for line in out.splitlines():
        if "Large-scale Atomic/Molecular Massively Parallel Simulator" in line:
            return line.split(" - ", 1)[1].strip()
    return "unknown"


@dataclass(frozen=True)
class LammpsCollision:
    """Outcome of one LAMMPS run, in the units of :class:`cohesive.integrator.CollisionResult`.

    Attributes
    ----------
    e : float
        Restitution coefficient -d(delta)/dt after the break / v0 [-].
    t_col : float
        Contact time [s]: from delta = 0 on approach (exact, the approach
        is force-free) to delta = delta_c on separation (linear
        interpolation between the last step in contact and the first out).
    delta_max : float
        Maximum overlap [m] (parabola through the three largest samples).
    J_c : float
        Cohesive impulse int F_adh dt [kg m/s], reconstructed from the
        overlap history with the JKR relations of :mod:`cohesive.physics.jkr`, as
        dt * sum of F_adh over the steps in contact (velocity Verlet
        delivers exactly dt * sum F_n as impulse).  0 at gamma = 0.
    impulse : float
        dt * sum of LAMMPS's own normal force over the contact [kg m/s];
        equals m* v0 (1 + e) up to round-off (a consistency check).
    max_force_mismatch : float
        max |F_LAMMPS - F_el(delta) - F_dis| / (3 pi gamma R* + max|F|)
        over the steps in contact, F_el from :mod:`cohesive.physics.jkr` and
        F_dis = 2 A E* a d(delta)/dt with LAMMPS's half-step velocity:
        checks the parameter mapping [-].
    separated : bool
        False if the run hit its step cap still in contact (stuck).
    dt : float
        Time step used [s].
    n_steps : int
        Steps run.
    mass : float
        Particle mass LAMMPS used [kg].
    """

    e: float
    t_col: float
    delta_max: float
    J_c: float
    impulse: float
    max_force_mismatch: float
    separated: bool
    dt: float
    n_steps: int
    mass: float


def pair_parameters(r, rho, E, nu, gamma, A):
    """Effective pair and LAMMPS coefficients for two identical spheres.

    Parameters
    ----------
    r : float
        Radius [m].
    rho : float
        Density [kg/m^3].
    E : float
        Young's modulus [Pa].
    nu : float
        Poisson ratio [-].
    gamma : float
        Surface energy per surface [J/m^2].
    A : float
        Viscoelastic dissipation constant [s].

    Returns
    -------
    dict
        R_eff [m], m_eff [kg], E_eff [Pa], eta (LAMMPS eta_n0 = 2 A E*/m*,
        [1/(m s)]) and delta_c (pull-off overlap [m], 0 at gamma = 0).
    """
    p = identical_pair(r, rho, E, nu)
    eta = 2.0 * A * p.E_eff / p.m_eff
    delta_c = jkr.pull_off_overlap(p.R_eff, p.E_eff, gamma) if gamma > 0.0 else 0.0
    return {"R_eff": p.R_eff, "m_eff": p.m_eff, "E_eff": p.E_eff, "eta": eta, "delta_c": delta_c}


def _fmt(x: float) -> str:
    return repr(float(x))


def run_collision(r, rho, E, nu, gamma, A, v0, *, steps_per_hertz_time=2000, phase=0.5, normal=None,
                  executable=None, max_hertz_times=40.0, keep_dir=None, timeout=120):
    """Run one collision in LAMMPS and extract e, t_col, delta_max, J_c.

    Parameters
    ----------
    r, rho, E, nu : float
        Radius [m], density [kg/m^3], Young's modulus [Pa], Poisson ratio [-]
        of both spheres.
    gamma : float
        Surface energy per surface [J/m^2] (LAMMPS ``jkr`` cohesion).
    A : float
        Dissipation constant [s]; LAMMPS gets eta_n0 = 2 A E*/m*.
    v0 : float
        Relative approach speed [m/s], > 0.
    steps_per_hertz_time : float
        dt = t_H / steps_per_hertz_time, t_H the Hertz contact time
        (:func:`cohesive.physics.hertz.contact_time`).
    phase : float
        Where contact starts within a step, in [0, 1): the initial gap is
        (n + phase) v0 dt.  The event errors depend on it (first order in
        dt); :func:`run_pair` averages over phases.
    normal : {'jkr', 'hertz/material', None}
        LAMMPS normal model; None picks ``hertz/material`` at gamma = 0 and
        ``jkr`` otherwise (at gamma = 0 both are the Hertz law; ``jkr``
        then evaluates it through its closed-form quartic root, which
        loses ~1e-8 relative accuracy to cancellation near delta = 0).
    executable : str, optional
        LAMMPS binary; default :func:`find_lammps`.
    max_hertz_times : float
        Step cap, in Hertz contact times after the start of contact.
    keep_dir : str or Path, optional
        Run there and keep the files (default: a temporary directory).
    timeout : float
        Seconds before the LAMMPS process is killed [s].

    Returns
    -------
    LammpsCollision
    """
    exe = executable or find_lammps()
    if exe is None:
        raise FileNotFoundError("LAMMPS (lmp) not found: apt-get install lammps")
    if not v0 > 0.0:
        raise ValueError(f"v0 = {v0!r} must be > 0")
    if normal is None:
        normal = "jkr" if gamma > 0.0 else "hertz/material"
    if normal not in ("jkr", "hertz/material"):
        raise ValueError(f"normal = {normal!r}: 'jkr' or 'hertz/material'")
    if normal == "hertz/material" and gamma != 0.0:
        raise ValueError("hertz/material has no cohesion: use normal='jkr' for gamma > 0")

    par = pair_parameters(r, rho, E, nu, gamma, A)
    R, m, Es = par["R_eff"], par["m_eff"], par["E_eff"]
    t_H = hertz.contact_time(R, m, Es, v0)
    d_H = hertz.max_overlap(R, m, Es, v0)
    dt = t_H / steps_per_hertz_time
    # start about 0.05 delta_H apart: the approach is force-free, so this
    # only costs a few steps and fixes the (exact) contact start time
    # gap/v0 = (n_gap + phase) dt, a fraction `phase` into a step
    if not 0.0 <= phase < 1.0:
        raise ValueError(f"phase = {phase!r} must be in [0, 1)")
    n_gap = int(math.ceil(0.05 * d_H / (v0 * dt)))
    gap = (n_gap + phase) * v0 * dt
    t_start = gap / v0
    nmax = int(math.ceil((t_start + max_hertz_times * t_H) / dt))
    delta_c = par["delta_c"]
    # halt well past the break: 2 delta_c - 0.05 delta_H (< delta_c)
    dhalt = 2.0 * delta_c - 0.05 * d_H

    variables = {
        "r": r, "rho": rho, "E": E, "nu": nu, "gamma": gamma, "eta": par["eta"],
        "v0": v0, "gap": gap, "dt": dt, "nmax": nmax, "dhalt": dhalt,
    }

    def _run(workdir: Path):
        cmd = [exe, "-in", str(TEMPLATE), "-log", "none", "-screen", "screen.txt", "-nocite"]
        for k, v in variables.items():
            cmd += ["-var", k, str(v) if isinstance(v, int) else _fmt(v)]
        cmd += ["-var", "normal", normal, "-var", "out", "record.txt"]
        (workdir / "cmd.txt").write_text(" ".join(cmd) + "\n")
        proc = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, timeout=timeout)
        screen = workdir / "screen.txt"
        screen = screen.read_text(errors="replace") if screen.exists() else ""
        if proc.returncode != 0 or "DONE" not in screen or not (workdir / "record.txt").exists():
            raise RuntimeError(f"LAMMPS failed (rc {proc.returncode}): {' '.join(cmd)}\n"
                               f"{screen[-3000:]}\n{proc.stdout[-1000:]}\n{proc.stderr[-1000:]}")
        masses = [line.split()[1] for line in screen.splitlines() if line.startswith("MASS ")]
        return np.loadtxt(workdir / "record.txt", comments="#", ndmin=2), float(masses[-1])

    if keep_dir is not None:
        wd = Path(keep_dir)
        wd.mkdir(parents=True, exist_ok=True)
        data, mass = _run(wd)
    else:
        with tempfile.TemporaryDirectory(prefix="lmp_peer_") as tmp:
            data, mass = _run(Path(tmp))

    return _analyse(data, dt, v0, gamma, A, R, Es, delta_c, t_start, mass)


def _analyse(data, dt, v0, gamma, A, R, Es, delta_c, t_start, mass):
    """Turn the per-step record (step, delta, d delta/dt, F_n) into a LammpsCollision."""
    step = data[:, 0]
    delta = data[:, 1]
    w = data[:, 2]
    fn = data[:, 3]
    # LAMMPS's touch rule, replayed: starts at delta > 0, holds while delta > delta_c
    in_contact = np.zeros(len(delta), dtype=bool)
    touching = False
    for i, d in enumerate(delta):
        touching = d > delta_c if touching else d > 0.0
        in_contact[i] = touching
    idx = np.nonzero(in_contact)[0]
    if len(idx) == 0:
        raise RuntimeError("LAMMPS run never reached contact")
    # where LAMMPS applied a force, it must be our contact
    if np.any(fn[~in_contact] != 0.0):
        raise RuntimeError("LAMMPS applied a force outside the replayed contact (touch rule differs)")
    i0, i1 = idx[0], idx[-1]
    if np.any(~in_contact[i0:i1 + 1]):
        raise RuntimeError("contact broke and re-formed within one run")
    separated = i1 + 1 < len(delta) and delta[-1] < delta_c
    if separated:
        # linear interpolation of the crossing delta = delta_c
        da, db = delta[i1], delta[i1 + 1]
        frac = (da - delta_c) / (da - db)
        t_end = (step[i1] + frac) * dt
        t_col = t_end - t_start
        e = -w[-1] / v0
    else:
        t_col = math.inf
        e = 0.0
    # maximum overlap: parabola through the largest sample and its neighbours
    k = int(np.argmax(delta))
    d_max = delta[k]
    if 0 < k < len(delta) - 1:
        y0, y1, y2 = delta[k - 1], delta[k], delta[k + 1]
        den = y0 - 2.0 * y1 + y2
        if den < 0.0:
            d_max = y1 - 0.125 * (y2 - y0) ** 2 / den
    # reconstructed forces over the contact steps
    a = np.array([jkr.contact_radius(d, R, Es, gamma) if (gamma > 0.0 or d > 0.0) else 0.0 for d in delta[idx]])
    f_adh = np.sqrt(16.0 * math.pi * gamma * Es * a**3)
    f_el = 4.0 * Es * a**3 / (3.0 * R) - f_adh
    # LAMMPS's velocity Verlet evaluates the force at step n with the
    # half-step velocity v_(n-1/2) = (delta_n - delta_(n-1))/dt, not with
    # the full-step velocity it prints: the damping force lags by dt/2,
    # which makes damped runs first order in dt
    w_half = (delta[idx] - delta[idx - 1]) / dt
    f_dis = 2.0 * A * Es * a * w_half  # = eta_n0 m* a d(delta)/dt
    f_model = f_el + f_dis
    scale = 3.0 * math.pi * gamma * R + np.max(np.abs(fn[idx]))
    mismatch = float(np.max(np.abs(fn[idx] - f_model)) / scale)
    J_c = float(dt * np.sum(f_adh))
    impulse = float(dt * np.sum(fn[idx]))
    return LammpsCollision(
        e=float(e), t_col=float(t_col), delta_max=float(d_max), J_c=J_c, impulse=impulse,
        max_force_mismatch=mismatch, separated=bool(separated), dt=dt, n_steps=int(step[-1]),
        mass=mass,
    )


#: outputs that run_pair averages and error-estimates
PEER_OUTPUTS = ("e", "t_col", "delta_max", "J_c")


@dataclass(frozen=True)
class PeerEstimate:
    """LAMMPS result at dt/2 with its time-step error estimated from dt.

    Every run is repeated at several contact-start phases (where in a step
    contact begins): the force jumps at contact start and break make a
    single run's error first order in dt and dependent on that phase.

    Attributes
    ----------
    value : dict
        Phase mean of the dt/2 runs, per output in :data:`PEER_OUTPUTS`.
    coarse : dict
        Phase mean of the dt runs.
    spread : dict
        Half the range over phases of the dt/2 runs: the size of the
        first-order event error of one run.
    error : dict
        Error estimate of ``value``: max(|value - coarse|, spread).  For a
        first-order error |value - coarse| is the error of ``value`` itself
        (an overestimate 3x if the error is second order); the phase mean
        is closer to the limit than one run, so ``spread`` bounds it too.
    fine_runs, coarse_runs : tuple of LammpsCollision
        The individual runs.
    dt : float
        The fine time step [s].
    """

    value: dict
    coarse: dict
    spread: dict
    error: dict
    fine_runs: tuple
    coarse_runs: tuple
    dt: float


def run_pair(r, rho, E, nu, gamma, A, v0, *, steps_per_hertz_time=8000, phases=(0.0, 0.25, 0.5, 0.75),
             workers=4, **kwargs):
    """Run at dt = t_H/steps_per_hertz_time and dt/2, each at several phases.

    Parameters
    ----------
    r, rho, E, nu, gamma, A, v0 : float
        As in :func:`run_collision` ([m], [kg/m^3], [Pa], [-], [J/m^2], [s], [m/s]).
    steps_per_hertz_time : float
        Coarse resolution; the fine runs use twice as many steps.
    phases : sequence of float
        Contact-start phases in [0, 1) (see :func:`run_collision`).
    workers : int
        LAMMPS processes run at once (their start-up is mostly idle time).
    **kwargs
        Passed to :func:`run_collision`.

    Returns
    -------
    PeerEstimate
    """
    jobs = [(n, ph) for n in (steps_per_hertz_time, 2 * steps_per_hertz_time) for ph in phases]
    with ThreadPoolExecutor(max_workers=workers) as pool:
        runs = list(pool.map(
            lambda job: run_collision(r, rho, E, nu, gamma, A, v0, steps_per_hertz_time=job[0],
                                      phase=job[1], **kwargs), jobs))
    k = len(phases)
    coarse_runs, fine_runs = tuple(runs[:k]), tuple(runs[k:])
    if not all(x.separated for x in runs):
        raise RuntimeError("a LAMMPS run did not separate (stuck or step cap): no peer value")
    value, coarse, spread, error = {}, {}, {}, {}
    for key in PEER_OUTPUTS:
        f = np.array([getattr(x, key) for x in fine_runs])
        c = np.array([getattr(x, key) for x in coarse_runs])
        value[key] = float(f.mean())
        coarse[key] = float(c.mean())
        spread[key] = float(0.5 * np.ptp(f))
        error[key] = max(abs(value[key] - coarse[key]), spread[key])
    return PeerEstimate(value=value, coarse=coarse, spread=spread, error=error,
                        fine_runs=fine_runs, coarse_runs=coarse_runs, dt=fine_runs[0].dt)
