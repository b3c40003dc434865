"""Soft-sphere collision integrator: JKR adhesion + viscoelastic damping.

See :mod:`cohesive.integrator.kernels` for the formulation,
:mod:`cohesive.integrator.outputs` for statuses and output positions and
:mod:`cohesive.integrator.api` for the Python entry points.
"""
from cohesive.integrator.api import (
    DEFAULT_RTOL,
    DEFAULT_STEPS_PER_HERTZ_TIME,
    CollisionResult,
    collide,
    collide_batch,
    status_message,
)
from cohesive.integrator.kernels import METHODS, collide_kernel, collide_scaled
from cohesive.integrator.outputs import EXTRA_KEYS, INPUT_KEYS, OUTPUT_KEYS, STATUS_MESSAGES

__all__ = [
    "CollisionResult",
    "collide",
    "collide_batch",
    "collide_kernel",
    "collide_scaled",
    "OUTPUT_KEYS",
    "EXTRA_KEYS",
    "INPUT_KEYS",
    "METHODS",
    "STATUS_MESSAGES",
    "DEFAULT_RTOL",
    "DEFAULT_STEPS_PER_HERTZ_TIME",
    "status_message",
]
