"""Hard-sphere scenes of the paper's Section 8 (docs/scenes.md).

Modules
-------
engine     numba kernels (package): cell lists, per-step event queue, merges, walls, drag;
           the collision outcome comes from cohesive.providers
fluid      1-D fixed-flow-rate channel flow and its analytic start-up series
placement  seeded non-overlapping random sphere placement
system     frozen Domain / CollisionModel / ChannelFluid, ParticleSystem
record     CollisionRecord (every collision of a run, in time order)
common     Material (a Particle and its A), confidence intervals, seeds
pair, clouds, channel   the three scenes
analysis   impact speeds, sticking speeds and energy budgets of the records
workflow   glue for workflow/rules/40_scenes.smk (figures: cohesive.study.plotting.scenes)
"""
