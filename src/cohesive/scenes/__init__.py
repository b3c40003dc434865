"""Hard-sphere scenes of the paper's Section 8 (docs/scenes.md).

Modules
-------
engine     numba kernels: cell lists, per-step event queue, merges, walls, drag
fluid      1-D fixed-flow-rate channel flow and its analytic start-up series
outcome    (e_m, J_c) per collision: constant, closures, cohesion providers
placement  seeded non-overlapping random sphere placement
system     frozen Domain / CollisionModel / ChannelFluid, ParticleSystem, CollisionRecord
common     Material, Outcome (named providers), confidence intervals
pair, clouds, channel   the three scenes
workflow, figures       glue for workflow/rules/40_scenes.smk
"""
