"""Every figure of the pipeline, one module per kind; one style (:mod:`.style`) for all.

parity     parity plots of the closures (Fig. 6 style)
section6   the paper's Figs. 3-5 from the Section 6 grid
scenes     the scene figures (paper Figs. 8, 9, 11-14)
tradeoffs  the trade-off figures (integrator cost vs error, closure learning curve, scene providers)
style      provider colours and markers, CI error bars, log axes, saving PNG + PDF (+ CSV data)

The tables behind the trade-off figures are computed in ``cohesive.study.tradeoffs_*``.
Importing this package imports matplotlib (Agg backend); nothing below the
study layer imports it.
"""
