"""Extended hard-sphere collision model (Kosinski & Hoffmann 2011, docs/model.md §7).

Operators (each a numba kernel plus a validating Python wrapper):

pair         :func:`collide_pair` / ``collide_pair_kernel`` - two spheres
wall         :func:`collide_wall` / ``collide_wall_kernel`` - sphere and flat wall
agglomerate  :func:`agglomerate`, :func:`merge` / ``agglomerate_kernel``,
             ``merge_kernel`` - the rigid pair and the merged sphere
contact      Coulomb tangential impulse, friction-load and regime codes
rigid        ``collide_bodies_kernel`` - the contact of two rigid sphere bodies
             (normal effective mass, K matrix), the free rotation of a
             two-sphere body (docs/hardsphere.md, section 10)

The derivation is in docs/hardsphere.md.
"""
from cohesive.hardsphere.agglomerate import agglomerate, agglomerate_kernel, kinetic_energy_kernel, merge, merge_kernel
from cohesive.hardsphere.contact import AGGLOMERATED, FRICTION_LOADS, REBOUND_SLIDE, REBOUND_STICK, friction_load_code
from cohesive.hardsphere.pair import collide_pair, collide_pair_kernel
from cohesive.hardsphere.wall import collide_wall, collide_wall_kernel

__all__ = [
    "AGGLOMERATED",
    "FRICTION_LOADS",
    "REBOUND_SLIDE",
    "REBOUND_STICK",
    "agglomerate",
    "agglomerate_kernel",
    "collide_pair",
    "collide_pair_kernel",
    "collide_wall",
    "collide_wall_kernel",
    "friction_load_code",
    "kinetic_energy_kernel",
    "merge",
    "merge_kernel",
]
