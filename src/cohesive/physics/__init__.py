"""Physics layer: the contact mechanics every other layer builds on.

Modules
-------
validation   physical-input checks with messages that name the parameter
properties   particle / wall inputs -> pair properties R*, m*, E*
hertz        Hertz scales (overlap, contact radius, force, contact time)
jkr          JKR relations (contact radius, forces, dissipation, break points)
scaling      non-dimensionalisation by the Hertz scales: g, beta, kappa
groups       the Buckingham-Pi groups of the paper (one place)

Nothing here imports from a higher layer (tests/test_layers.py).
"""
