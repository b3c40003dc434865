"""Status codes and output records of the collision integrator: the one place they are defined.

:func:`cohesive.integrator.kernels.collide_kernel` returns a flat tuple (numba
kernels cannot return dicts); its positions are the ``OUT_*`` constants
below, in the order of :data:`KERNEL_FIELDS`.  No other module knows a
position: callers index ``r[OUT_E]``, ``r[OUT_STATUS]``, ...
"""
from __future__ import annotations

# ---------------------------------------------------------------- statuses
STATUS_SEPARATED = 0
STATUS_STUCK = 1
STATUS_MAX_STEPS = -1
STATUS_NONFINITE = -2
STATUS_UNSTABLE = -3
STATUS_UNPHYSICAL = -4
STATUS_MESSAGES = {
    STATUS_SEPARATED: "the pair separated at the break point",
    STATUS_STUCK: "the pair turned back inside the adhesive well: stuck",
    STATUS_MAX_STEPS: "step cap reached before the contact ended",
    STATUS_NONFINITE: "the state became non-finite",
    STATUS_UNSTABLE: "the energy increased over the collision: the step is beyond the method's stability "
                     "limit or accuracy",
    STATUS_UNPHYSICAL: "an output violates a physical bound (e outside [0, 1] or a negative cohesive impulse)",
}

# ------------------------------------------- positions in collide_kernel's tuple
OUT_J_C = 0  #: J_c [kg m/s]
OUT_J_C_COMP = 1  #: J_c_comp [kg m/s]
OUT_J_C_REC = 2  #: J_c_rec [kg m/s]
OUT_E = 3  #: e [-]
OUT_T_COL = 4  #: t_col [s]
OUT_A_MAX = 5  #: a_max [m]
OUT_DELTA_MAX = 6  #: delta_max [m]
OUT_STUCK = 7  #: 1.0 stuck, 0.0 not
OUT_STATUS = 8  #: status code (int)
OUT_N_STEPS = 9  #: step attempts (int)
OUT_N_EVAL = 10  #: force evaluations (int)
OUT_J_EL = 11  #: impulse of F_el [kg m/s]
OUT_J_DIS = 12  #: impulse of F_dis [kg m/s]
KERNEL_FIELDS = (
    "J_c", "J_c_comp", "J_c_rec", "e", "t_col", "a_max", "delta_max", "stuck", "status",
    "n_steps", "n_eval", "J_el", "J_dis",
)  # fmt: skip

# ------------------------------------------------ keys of the Python API
#: keys of :func:`collide_batch` and of the CLI's JSON / CSV output
OUTPUT_KEYS = ("J_c", "J_c_comp", "J_c_rec", "e", "e_m", "t_col", "a_max", "delta_max", "stuck", "status")
#: further per-collision diagnostics returned by :func:`collide_batch`
EXTRA_KEYS = ("n_steps", "n_eval", "J_el", "J_dis")
INPUT_KEYS = ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")
#: allowed range of each input (cohesive.physics.validation kinds), in INPUT_KEYS order
INPUT_KINDS = ("positive", "positive", "positive", "nonnegative", "nonnegative", "positive")
#: columns of collide_batch's work array: the kernel's fields, then e_m
BATCH_COLUMNS = KERNEL_FIELDS + ("e_m",)
COL_E_M = len(KERNEL_FIELDS)
#: integer-valued outputs
INT_KEYS = ("status", "n_steps", "n_eval")
