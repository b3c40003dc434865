# Closure fits (one job per study x closure, so editing one closure refits only it),
# parity plots, the tables and the paper's printed fits side by side.


rule fit_closure:
    input:
        lambda wc: P.closure_table(config, wc.study, wc.closure),
        code=code("fit_closure.py"),
    output:
        json="results/closures/{study}/{closure}.json",
        predictions="results/closures/{study}/{closure}.predictions.parquet",
    log:
        "results/logs/fit/{study}/{closure}.log",
    benchmark:
        "results/benchmarks/fit/{study}/{closure}.tsv"
    threads: 1
    params:
        spec=lambda wc: P.canonical(config["closures"][wc.closure]),
        integrator=P.canonical(P.integrator_settings(config, ROOT / "workflow" / "schemas" / "config.schema.yaml")),
    script:
        "../scripts/fit_closure.py"


rule parity_plots:
    """Parity plots of every closure of one study (one job: plotting is cheap, start-up is not)."""
    input:
        json=expand("results/closures/{{study}}/{closure}.json", closure=CLOSURES),
        predictions=expand("results/closures/{{study}}/{closure}.predictions.parquet", closure=CLOSURES),
        code=code("parity_plots.py"),
    output:
        png=report(
            expand("results/figures/parity/{{study}}/{closure}.png", closure=CLOSURES),
            category="Parity plots",
            subcategory="{study}",
            caption="../report/parity.rst",
        ),
        extra=expand("results/figures/parity/{{study}}/{closure}.{ext}", closure=CLOSURES, ext=["pdf", "csv"]),
    log:
        "results/logs/parity/{study}.log",
    benchmark:
        "results/benchmarks/parity/{study}.tsv"
    threads: 1
    script:
        "../scripts/parity_plots.py"


rule closure_tables:
    input:
        closures=expand("results/closures/{study}/{closure}.json", study=STUDIES, closure=CLOSURES),
        map_metrics=expand("results/closures/{study}/map.metrics.csv", study=STUDIES) if CMAP_CLOSURE_STEM else [],
        code=code("closure_tables.py"),
    output:
        parameters=report("results/closures.csv", category="Tables", caption="../report/closures.rst"),
        metrics=report("results/closure_metrics.csv", category="Tables", caption="../report/metrics.rst"),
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
        code=code("paper_comparison.py"),
    output:
        report("results/paper_comparison.csv", category="Tables", caption="../report/paper.rst"),
    log:
        "results/logs/paper_comparison.log",
    benchmark:
        "results/benchmarks/paper_comparison.tsv"
    threads: 1
    params:
        studies=STUDIES,
    script:
        "../scripts/paper_comparison.py"


ALL_TARGETS.extend(
    ["results/closures.csv", "results/closure_metrics.csv", "results/paper_comparison.csv"]
    + expand(
        "results/figures/parity/{study}/{closure}.{ext}", study=STUDIES, closure=CLOSURES, ext=["png", "pdf", "csv"]
    )
)
