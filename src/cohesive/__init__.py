"""cohesive: the cohesive impulse for the extended hard-sphere collision model.

Modules
-------
validation   physical-input checks with messages that name the parameter
properties   particle / wall inputs -> pair properties R*, m*, E*
hertz        Hertz scales (overlap, contact radius, force, contact time)
jkr          JKR relations (contact radius, forces, dissipation, break points)
groups       the Buckingham-Pi groups of the paper (one place)
integrator   the soft-sphere collision integrator (numba)
"""

__version__ = "0.1.0"
