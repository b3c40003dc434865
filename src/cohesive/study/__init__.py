"""Study layer: the glue between the physics and the Snakemake workflow.

Modules
-------
designs      Buckingham-Pi sampling designs (studies, boxes, samplers)
simulation   design tables through the soft-sphere integrator
pipeline     config checks, chunks, hashes, atomic io, logging
tables       closure parameter/metric tables, the paper's printed fits beside ours
figures      parity plots and the paper's Figs. 3-5
performance  cost and accuracy of the integrator's methods
tradeoffs    speed-accuracy trade-offs and the extremes stress study

Kept out of the package ``__init__``: importing one module here imports only
what it needs, so a rule's code dependency stays narrow.
"""
