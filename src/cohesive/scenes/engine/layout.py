"""Layout of the scene engine's flat arrays: named indices, the only place that knows a position.

``matf`` (float model vector), ``mati`` (integer model vector), ``fluid``
(fluid parameters), the collision record columns ``rec_f`` / ``rec_i`` and
the run status codes returned by :func:`cohesive.scenes.engine.advance`.
"""
from __future__ import annotations

# indices of the float material/model vector ``matf``: E* [Pa], gamma [J/m^2],
# A [s], friction [-], wall restitution [-], wall friction [-], gravity [m/s^2],
# the constant e_m [-] used instead of the provider's when mati[MI_EMFIX] != 0
MF_ESTAR, MF_GAMMA, MF_A, MF_F, MF_EWALL, MF_FWALL, MF_GX, MF_GY, MF_GZ, MF_EMFIX = range(10)
N_MATF = 10
# indices of the integer model vector ``mati``: provider kind, friction load, event cap,
# refuse (1: stop at the first collision outside the provider's fitted region);
# zero is the default model: MI_NOROT != 0 switches rotation off (no tangential
# impulse, agglomerates do not spin), MI_EMFIX != 0 replaces the provider's e_m
# by matf[MF_EMFIX], MI_RIGID != 0 keeps a sticking pair of spheres as a rigid
# two-sphere body (table ``bdy``) instead of merging it into one sphere
MI_KIND, MI_FLOAD, MI_MAXEV, MI_REFUSE, MI_NOROT, MI_EMFIX, MI_RIGID = range(7)
N_MATI = 7
# columns of the body table ``bdy`` (one row per original particle id; the row
# of a slot's surviving id describes the body the slot stands for): kind
# (BODY_SPHERE or BODY_PAIR), the unit axis from sphere 1 to sphere 2 at the
# start of the step (extrapolated back along the free rotation, like x0), the
# distances of the two centres from the centre of mass [m], their radii [m]
# and masses [kg], the angular momentum about the centre of mass [kg m^2/s]
# and the principal moments I_perp, I_par [kg m^2].  A BODY_PAIR slot holds
# the centre of mass in x0, its velocity in vel, the total mass in mass, the
# bounding radius max(d_k + r_k) in rad and the angular velocity in omg.
BD_KIND, BD_AX, BD_D1, BD_D2, BD_R1, BD_R2, BD_M1, BD_M2, BD_L, BD_IPERP, BD_IPAR = 0, 1, 4, 5, 6, 7, 8, 9, 10, 13, 14
N_BD = 15
BODY_SPHERE, BODY_PAIR = 0, 1
# indices of the fluid parameter vector ``fluid``
FL_ON, FL_H, FL_NU, FL_RHO, FL_UBULK, FL_TWOWAY, FL_LX, FL_LZ = range(8)
N_FLUID = 8

# record columns: float (time [s], normal speed [m/s], e_m [-], J_c [kg m/s],
# then the extras: tangential relative speed of the centres at contact [m/s],
# R* [m], m* [kg], kinetic-energy change of the collision [J] (to the rigid
# two-sphere body for an agglomeration) and of the merge that replaces that
# body by one sphere [J])
RF_T, RF_VN, RF_EM, RF_JC, RF_VT, RF_REFF, RF_MEFF, RF_DKE, RF_DKEM = range(9)
N_RF = 9
N_RX = 5  # the extras RF_VT ... RF_DKEM, in that order
# record columns: int (slot i, slot j or -1 - wall, agglomerated flag,
# provider inputs inside its fitted region: 1 / 0; walls 1)
RI_I, RI_J, RI_AGG, RI_INRANGE = range(4)
N_RI = 4

STATUS_OK = 0
STATUS_EVENT_CAP = 1
STATUS_PROVIDER_FAILED = 2
STATUS_STEP_TOO_LARGE = 3
STATUS_OUT_OF_RANGE = 4
