# Speed-accuracy trade-offs and the extremes stress study (issue 6).
# Timings in integrator.csv are wall-clock (best of `repeats`, one thread):
# they are the one output that differs between runs; every error column is
# deterministic.
TRADEOFFS = config.get("tradeoffs", {})


if "integrator" in TRADEOFFS:

    rule tradeoff_integrator:
        input:
            design=f"results/{TRADEOFFS['integrator']['study']}/design.parquet",
            warm=rules.warm_numba.output,
        output:
            table=report("results/tradeoffs/integrator.csv", category="Trade-offs", caption="../report/tradeoff_integrator.rst"),
            figure=report("results/tradeoffs/integrator.png", category="Trade-offs", caption="../report/tradeoff_integrator.rst"),
        params:
            spec=P.canonical(TRADEOFFS["integrator"]),
            integrator=INTEGRATOR,
            code=SIM_HASH,
        log:
            "results/logs/tradeoffs/integrator.log",
        benchmark:
            "results/benchmarks/tradeoffs/integrator.tsv"
        threads: 1
        script:
            "../scripts/tradeoff_integrator.py"

    ALL_TARGETS.extend(rules.tradeoff_integrator.output)


if "extremes" in TRADEOFFS:

    rule tradeoff_extremes:
        input:
            warm=rules.warm_numba.output,
        output:
            summary=report("results/tradeoffs/extremes.csv", category="Trade-offs", caption="../report/tradeoff_extremes.rst"),
            points="results/tradeoffs/extremes_points.parquet",
        params:
            spec=P.canonical(TRADEOFFS["extremes"]),
            integrator=INTEGRATOR,
            code=SIM_HASH,
        log:
            "results/logs/tradeoffs/extremes.log",
        benchmark:
            "results/benchmarks/tradeoffs/extremes.tsv"
        threads: 2
        script:
            "../scripts/tradeoff_extremes.py"

    ALL_TARGETS.extend(rules.tradeoff_extremes.output)


if "learning_curve" in TRADEOFFS:

    rule tradeoff_learning_curve:
        input:
            points=f"results/{TRADEOFFS['learning_curve']['study']}/points.parquet",
        output:
            table=report("results/tradeoffs/learning_curve.csv", category="Trade-offs", caption="../report/tradeoff_learning.rst"),
            figure=report("results/tradeoffs/learning_curve.png", category="Trade-offs", caption="../report/tradeoff_learning.rst"),
        params:
            spec=P.canonical(TRADEOFFS["learning_curve"]),
            closures=P.canonical({c: config["closures"][c] for c in TRADEOFFS["learning_curve"]["closures"]}),
            code=FIT_HASH,
        log:
            "results/logs/tradeoffs/learning_curve.log",
        benchmark:
            "results/benchmarks/tradeoffs/learning_curve.tsv"
        threads: 1
        script:
            "../scripts/tradeoff_learning_curve.py"

    ALL_TARGETS.extend(rules.tradeoff_learning_curve.output)
