# The paper's Section 6 grid and its Figs. 3-5 (J_c, t_col, a_max vs gamma).

FIGS = ["fig3", "fig4", "fig5"]


rule section6_grid:
    input:
        warm=rules.warm_numba.output,
        code=code("section6_grid.py"),
    output:
        parquet="results/section6/grid.parquet",
        csv="results/section6/grid.csv",
    log:
        "results/logs/section6_grid.log",
    benchmark:
        "results/benchmarks/section6_grid.tsv"
    threads: 2
    params:
        gamma=P.canonical(config.get("figures", {}).get("gamma", {"min": 0.0, "max": 1.0, "n": 101})),
        integrator=INTEGRATOR,
    script:
        "../scripts/section6_grid.py"


rule section6_figures:
    """Figs. 3-5, each as PNG with its data as CSV."""
    input:
        "results/section6/grid.parquet",
        code=code("section6_figures.py"),
    output:
        png=report(
            expand("results/figures/{fig}.png", fig=FIGS),
            category="Figures 3-5",
            caption="../report/section6.rst",
        ),
        csv=expand("results/figures/{fig}.csv", fig=FIGS),
        pdf=expand("results/figures/{fig}.pdf", fig=FIGS),
    log:
        "results/logs/section6_figures.log",
    benchmark:
        "results/benchmarks/section6_figures.tsv"
    threads: 1
    params:
        figs=FIGS,
    script:
        "../scripts/section6_figures.py"


ALL_TARGETS.extend(expand("results/figures/{fig}.{ext}", fig=FIGS, ext=["png", "pdf", "csv"]))
