"""Layout of the providers' kernel arrays: kind codes and named indices (the only place that knows a position).

A provider's numba form is ``(kind, iparams, fparams)``;
:func:`cohesive.providers.kernel.provider_outcome` dispatches on ``kind``
and the kind's own kernel reads its parameters through the indices below.
The outcome is the tuple (e_m, J_c, J_c_comp, J_c_rec), indexed by
``PO_*`` wherever it is stored in an array.
"""
from __future__ import annotations

#: provider kind codes (a new kind takes the next free code)
KIND_NONE = 0
KIND_DIRECT = 1
KIND_CLOSURE = 2
KIND_FIXED = 3
KIND_MAP = 4
PROVIDER_KINDS = {"none": KIND_NONE, "direct": KIND_DIRECT, "closure": KIND_CLOSURE, "fixed": KIND_FIXED,
                  "map": KIND_MAP}

#: fields of the provider-outcome tuple / columns of a batch of outcomes (PO = provider outcome;
#: not the positions in collide_kernel's result, which are cohesive.integrator.outputs.OUT_*)
PO_E_M, PO_J_C, PO_J_C_COMP, PO_J_C_REC = range(4)
N_PO = 4

# kinds none and direct (the soft-sphere integrator): iparams / fparams
IP_METHOD, IP_LAW, IP_BREAK, IP_MAX_STEPS, IP_IMPULSE = range(5)
N_IP_INTEGRATOR = 5
FP_RTOL, FP_STEPS = range(2)
N_FP_INTEGRATOR = 2

# kind fixed: fparams = [e_m [-], J_c [kg m/s]]
FP_FIXED_E_M, FP_FIXED_J_C = range(2)
N_FP_FIXED = 2

# kind closure: iparams starts with a header of segment lengths, then the
# closures' own kernel arrays (cohesive.closures.Closure.kernel_arrays) one
# after the other: e_m, impulse, v_stick (length 0: no sticking closure)
CL_E_M, CL_IMPULSE, CL_V_STICK = range(3)
N_CL = 3
#: iparams[IP_CL_NI + k] = length of closure k's int array, iparams[IP_CL_NF + k] of its float array
IP_CL_NI = 0
IP_CL_NF = N_CL
CL_HEADER = 2 * N_CL

# kind map (the collision map, cohesive.collision_map): iparams = [the integrator's
# iparams of the fall-back outside the map's domain (N_IP_INTEGRATOR, IP_IMPULSE
# included), the length of meta, per tree (strip, boundary, zero, comp, trans, over; the order of
# CollisionMap.data) its shape (n_nodes, n_patches, n_out, nx, ny, grid_x, grid_y),
# then per tree its nodes (n_nodes x 3) and index grid (grid_x x grid_y), row-major];
# fparams = [the integrator's fparams (N_FP_INTEGRATOR), meta, then per tree split,
# box (n_patches x 4), coef (n_patches x n_out x nx x ny), gbox (4), row-major]
IP_MAP_NMETA = N_IP_INTEGRATOR
IP_MAP_TREES = N_IP_INTEGRATOR + 1
N_MAP_TREES = 6
N_MAP_SHAPE = 7
MAP_HEADER = IP_MAP_TREES + N_MAP_TREES * N_MAP_SHAPE
FP_MAP_META = N_FP_INTEGRATOR

#: which impulse a ``direct`` or ``map`` provider returns (iparams[IP_IMPULSE])
IMPULSE_PAPER = 0
IMPULSE_CONSISTENT = 1
IMPULSES = {"paper": IMPULSE_PAPER, "consistent": IMPULSE_CONSISTENT}

#: what happens outside a closure's fitted range (Python form and scenes)
OUT_OF_RANGE = ("warn", "error", "ignore")
