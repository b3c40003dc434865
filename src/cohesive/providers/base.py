"""What every provider shares: its name, input validation and the Python form of :meth:`Provider.outcome`."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from cohesive.integrator.outputs import INPUT_KEYS, INPUT_KINDS
from cohesive.physics.validation import check_array
from cohesive.providers.layout import N_PO

# the six inputs and their checks are the integrator's (one definition for every provider kind)
INPUT_NAMES = INPUT_KEYS


def validated_inputs(R_eff, m_eff, E_eff, gamma, A, v0):
    """Broadcast shape and flat, contiguous, checked float copies of the six inputs.

    Raises
    ------
    cohesive.physics.validation.InputError
        Naming the array and its first bad index.
    """
    arrays = np.broadcast_arrays(*(np.asarray(q, dtype=float) for q in (R_eff, m_eff, E_eff, gamma, A, v0)))
    flat = [np.ascontiguousarray(a.ravel()) for a in arrays]
    for name, arr, kind in zip(INPUT_NAMES, flat, INPUT_KINDS):
        check_array(name, arr, kind)
    return arrays[0].shape, flat


@dataclass(frozen=True)
class Provider:
    """Base of the cohesion providers.

    Attributes
    ----------
    name : str
        Label (the key of ``scenes.providers`` in a scene config); not part
        of equality.
    """

    name: str = field(default="", kw_only=True, compare=False)

    #: what :meth:`outcome` / the scenes do outside the fitted range (closure kinds override)
    on_out_of_range = "ignore"

    def kernel_arrays(self):
        """(kind, iparams, fparams) of the numba form (:func:`cohesive.providers.kernel.provider_outcome`)."""
        raise NotImplementedError(f"{type(self).__name__} defines no kernel arrays")

    def check_range(self, flat) -> None:
        """Warn or refuse outside the fitted range (closure kinds); nothing for the others."""

    def raw_outcome(self, flat) -> np.ndarray:
        """Outcomes of validated flat inputs, shape (n, N_PO) (``PO_*`` columns); no range check."""
        from cohesive.providers.kernel import outcome_batch  # the dispatcher imports every kind module

        kind, ip, fp = self.kernel_arrays()
        out = np.empty((flat[0].shape[0], N_PO))
        outcome_batch(kind, ip, fp, *flat, out)
        return out

    def outcome(self, R_eff, m_eff, E_eff, gamma, A, v0):
        """e_m, J_c, J_c_comp, J_c_rec for arrays of collisions.

        Parameters
        ----------
        R_eff, m_eff, E_eff : array_like
            R* [m], m* [kg], E* [Pa], > 0.
        gamma : array_like
            Surface energy per surface [J/m^2], >= 0.
        A : array_like
            Dissipation constant [s], >= 0.
        v0 : array_like
            Normal approach speed [m/s], > 0.

        Returns
        -------
        e_m, J_c, J_c_comp, J_c_rec : ndarray
            [-], [kg m/s] x 3, broadcast shape of the inputs.

        Raises
        ------
        cohesive.physics.validation.InputError
            On invalid input (naming the array and the first bad index).
        cohesive.closures.ClosureRangeError
            Closure kinds with ``on_out_of_range="error"`` outside a fitted
            range (``"warn"``: ClosureRangeWarning).
        RuntimeError
            If the soft-sphere integrator failed for some collision.
        """
        shape, flat = validated_inputs(R_eff, m_eff, E_eff, gamma, A, v0)
        self.check_range(flat)
        out = self.raw_outcome(flat)
        self.check_failed(flat, out)
        return tuple(out[:, j].reshape(shape) for j in range(N_PO))

    def check_failed(self, flat, out) -> None:
        """Raise if a kernel returned NaN (kinds that can fail override)."""
