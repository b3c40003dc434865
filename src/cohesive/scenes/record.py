"""The collision record of a scene run: every collision, in time order.

:class:`CollisionRecord` is what :attr:`cohesive.scenes.system.ParticleSystem.record`
returns; the engine writes it as two arrays (``rec_f``, ``rec_i``) laid out by
the ``RF_*`` / ``RI_*`` positions of :mod:`cohesive.scenes.engine.layout`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cohesive.scenes import engine


@dataclass(frozen=True)
class CollisionRecord:
    """Every collision, in time order.

    Attributes
    ----------
    t : ndarray
        Time [s].
    i, j : ndarray of int
        Slots of the two particles (i < j); j = -1 - w for wall w.
    vn : ndarray
        Normal approach speed [m/s].
    e_m : ndarray
        Mechanical restitution coefficient [-] (the wall's e for walls).
    J_c : ndarray
        Cohesive impulse [kg m/s] (inf: stuck soft-sphere contact).
    agglomerated : ndarray of bool
    in_range : ndarray of bool
        The provider's inputs lay inside its fitted region (always True for
        walls and for the fixed, none and direct kinds).
    vt : ndarray
        Tangential relative speed of the centres at contact [m/s]; the
        impact parameter b/(r_i + r_j) is vt/sqrt(vn^2 + vt^2).
    R_eff, m_eff : ndarray
        R* [m] and m* [kg] of the pair (r and m of the particle for walls).
    dKE : ndarray
        Kinetic-energy change (translation + rotation) of the collision [J];
        for an agglomeration the change to the rigid two-sphere body.
    dKE_merge : ndarray
        Kinetic-energy change [J] when that rigid body is replaced by one
        sphere (0 for rebounds): > 0 is energy the merge injects.
    """

    t: np.ndarray
    i: np.ndarray
    j: np.ndarray
    vn: np.ndarray
    e_m: np.ndarray
    J_c: np.ndarray
    agglomerated: np.ndarray
    in_range: np.ndarray
    vt: np.ndarray
    R_eff: np.ndarray
    m_eff: np.ndarray
    dKE: np.ndarray
    dKE_merge: np.ndarray

    @classmethod
    def from_arrays(cls, rec_f, rec_i, n):
        return cls(
            t=rec_f[:n, engine.RF_T].copy(),
            i=rec_i[:n, engine.RI_I].copy(),
            j=rec_i[:n, engine.RI_J].copy(),
            vn=rec_f[:n, engine.RF_VN].copy(),
            e_m=rec_f[:n, engine.RF_EM].copy(),
            J_c=rec_f[:n, engine.RF_JC].copy(),
            agglomerated=rec_i[:n, engine.RI_AGG].astype(bool),
            in_range=rec_i[:n, engine.RI_INRANGE].astype(bool),
            vt=rec_f[:n, engine.RF_VT].copy(),
            R_eff=rec_f[:n, engine.RF_REFF].copy(),
            m_eff=rec_f[:n, engine.RF_MEFF].copy(),
            dKE=rec_f[:n, engine.RF_DKE].copy(),
            dKE_merge=rec_f[:n, engine.RF_DKEM].copy(),
        )

    def __len__(self):
        return int(self.t.shape[0])

    def particle_mask(self, t_max=np.inf):
        """Particle-particle collisions with t <= t_max."""
        return (self.j >= 0) & (self.t <= t_max)

    def efficiency(self, t_max=np.inf):
        """Agglomerating / all particle-particle collisions up to t_max (nan if none)."""
        m = self.particle_mask(t_max)
        n = int(m.sum())
        return float(self.agglomerated[m].sum()) / n if n else float("nan")

    def out_of_range_count(self, t_max=np.inf):
        """Particle-particle collisions up to t_max whose provider inputs lay outside its fitted region."""
        return int((~self.in_range & self.particle_mask(t_max)).sum())

    def out_of_range_fraction(self, t_max=np.inf):
        """Share of the particle-particle collisions up to t_max outside the fitted region (0 if none)."""
        n = int(self.particle_mask(t_max).sum())
        return self.out_of_range_count(t_max) / n if n else 0.0

    def as_columns(self):
        """dict of the columns (for a DataFrame)."""
        return {
            "t": self.t, "i": self.i, "j": self.j, "vn": self.vn, "e_m": self.e_m,
            "J_c": self.J_c, "agglomerated": self.agglomerated, "in_range": self.in_range, "vt": self.vt,
            "R_eff": self.R_eff, "m_eff": self.m_eff, "dKE": self.dKE, "dKE_merge": self.dKE_merge,
        }
