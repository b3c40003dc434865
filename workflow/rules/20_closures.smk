# Closure fits (one job per study x closure, so editing one closure refits only it),
# parity plots, the tables and the paper's printed fits side by side.


rule fit_closure:
    input:
        lambda wc: P.closure_table(config, wc.study, wc.closure),
    output:
        json="results/closures/{study}/{closure}.json",
        predictions="results/closures/{study}/{closure}.predictions.parquet",
    params:
        spec=lambda wc: P.canonical(config["closures"][wc.closure]),
        integrator=INTEGRATOR,
        code=FIT_HASH,
    log:
        "results/logs/fit/{study}/{closure}.log",
    benchmark:
        "results/benchmarks/fit/{study}/{closure}.tsv"
    threads: 1
    script:
        "../scripts/fit_closure.py"


rule parity_plots:
    """Parity plots of every closure of one study (one job: plotting is cheap, start-up is not)."""
    input:
        json=expand("results/closures/{{study}}/{closure}.json", closure=CLOSURES),
        predictions=expand("results/closures/{{study}}/{closure}.predictions.parquet", closure=CLOSURES),
    output:
        report(
            expand("results/figures/parity/{{study}}/{closure}.png", closure=CLOSURES),
            category="Parity plots",
            subcategory="{study}",
            caption="../report/parity.rst",
        ),
    params:
        code=FIG_HASH,
    log:
        "results/logs/parity/{study}.log",
    benchmark:
        "results/benchmarks/parity/{study}.tsv"
    threads: 1
    script:
        "../scripts/parity_plots.py"


rule closure_tables:
    input:
        expand("results/closures/{study}/{closure}.json", study=STUDIES, closure=CLOSURES),
    output:
        parameters=report("results/closures.csv", category="Tables", caption="../report/closures.rst"),
        metrics=report("results/closure_metrics.csv", category="Tables", caption="../report/metrics.rst"),
    params:
        code=FIG_HASH,
    log:
        "results/logs/closure_tables.log",
    benchmark:
        "results/benchmarks/closure_tables.tsv"
    threads: 1
    script:
        "../scripts/closure_tables.py"


rule paper_comparison:
    input:
        points=expand("results/{study}/points.parquet", study=STUDIES),
        refits=P.comparable_closures(config),
    output:
        report("results/paper_comparison.csv", category="Tables", caption="../report/paper.rst"),
    params:
        studies=STUDIES,
        code=FIG_HASH,
    log:
        "results/logs/paper_comparison.log",
    benchmark:
        "results/benchmarks/paper_comparison.tsv"
    threads: 1
    script:
        "../scripts/paper_comparison.py"


ALL_TARGETS.extend(
    ["results/closures.csv", "results/closure_metrics.csv", "results/paper_comparison.csv"]
    + expand("results/figures/parity/{study}/{closure}.png", study=STUDIES, closure=CLOSURES)
)
