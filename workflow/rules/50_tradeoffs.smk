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
            code=code("tradeoff_integrator.py"),
        output:
            table=report(
                "results/tradeoffs/integrator.csv", category="Trade-offs", caption="../report/tradeoff_integrator.rst"
            ),
            figure=report(
                "results/tradeoffs/integrator.png", category="Trade-offs", caption="../report/tradeoff_integrator.rst"
            ),
            figure_pdf="results/tradeoffs/integrator.pdf",
        log:
            "results/logs/tradeoffs/integrator.log",
        benchmark:
            "results/benchmarks/tradeoffs/integrator.tsv"
        threads: 1
        params:
            spec=P.canonical(TRADEOFFS["integrator"]),
            integrator=INTEGRATOR,
        script:
            "../scripts/tradeoff_integrator.py"

    ALL_TARGETS.extend(rules.tradeoff_integrator.output)


if "extremes" in TRADEOFFS:

    rule tradeoff_extremes:
        input:
            warm=rules.warm_numba.output,
            code=code("tradeoff_extremes.py"),
        output:
            summary=report(
                "results/tradeoffs/extremes.csv", category="Trade-offs", caption="../report/tradeoff_extremes.rst"
            ),
            points="results/tradeoffs/extremes_points.parquet",
        log:
            "results/logs/tradeoffs/extremes.log",
        benchmark:
            "results/benchmarks/tradeoffs/extremes.tsv"
        threads: 2
        params:
            spec=P.canonical(TRADEOFFS["extremes"]),
            integrator=INTEGRATOR,
        script:
            "../scripts/tradeoff_extremes.py"

    ALL_TARGETS.extend(rules.tradeoff_extremes.output)


if "learning_curve" in TRADEOFFS:

    rule tradeoff_learning_curve:
        input:
            points=f"results/{TRADEOFFS['learning_curve']['study']}/points.parquet",
            code=code("tradeoff_learning_curve.py"),
        output:
            table=report(
                "results/tradeoffs/learning_curve.csv",
                category="Trade-offs",
                caption="../report/tradeoff_learning.rst",
            ),
            figure=report(
                "results/tradeoffs/learning_curve.png",
                category="Trade-offs",
                caption="../report/tradeoff_learning.rst",
            ),
            figure_pdf="results/tradeoffs/learning_curve.pdf",
        log:
            "results/logs/tradeoffs/learning_curve.log",
        benchmark:
            "results/benchmarks/tradeoffs/learning_curve.tsv"
        threads: 1
        params:
            spec=P.canonical(TRADEOFFS["learning_curve"]),
            closures=P.canonical({c: config["closures"][c] for c in TRADEOFFS["learning_curve"]["closures"]}),
        script:
            "../scripts/tradeoff_learning_curve.py"

    ALL_TARGETS.extend(rules.tradeoff_learning_curve.output)


if "scene_dt" in TRADEOFFS and "scenes" in config:

    rule tradeoff_scene_dt:
        input:
            _all_provider_inputs("clouds"),
            warm=SCENE_WARM,
            code=code("tradeoff_scene_dt.py"),
        output:
            table=report(
                "results/tradeoffs/scene_dt.csv", category="Trade-offs", caption="../report/tradeoff_scene_dt.rst"
            ),
        log:
            "results/logs/tradeoffs/scene_dt.log",
        benchmark:
            "results/benchmarks/tradeoffs/scene_dt.tsv"
        threads: 1
        params:
            spec=P.canonical(TRADEOFFS["scene_dt"]),
            cfg=P.canonical(config["scenes"]),
        script:
            "../scripts/tradeoff_scene_dt.py"

    ALL_TARGETS.extend(rules.tradeoff_scene_dt.output)


if "scene_providers" in TRADEOFFS and {"pair", "clouds", "channel"} <= set(config.get("scenes", {})):

    rule tradeoff_scene_providers:
        input:
            pair="results/scenes/pair/pair.csv",
            thresholds="results/scenes/pair/thresholds.csv",
            clouds="results/scenes/clouds/efficiency.csv",
            channel="results/scenes/channel/efficiency.csv",
            runs=[f"results/scenes/clouds/runs/{p}_g{i}.json" for p, i in CLOUD_RUNS]
            + [f"results/scenes/channel/runs/{p}_g{i}.json" for p, i in CHANNEL_RUNS],
            code=code("tradeoff_scene_providers.py"),
        output:
            table=report(
                "results/tradeoffs/scene_providers.csv",
                category="Trade-offs",
                caption="../report/tradeoff_scene_providers.rst",
            ),
            differences=report(
                "results/tradeoffs/scene_differences.csv",
                category="Trade-offs",
                caption="../report/tradeoff_scene_providers.rst",
            ),
            figure=report(
                "results/tradeoffs/scene_providers.png",
                category="Trade-offs",
                caption="../report/tradeoff_scene_providers.rst",
            ),
            figure_pdf="results/tradeoffs/scene_providers.pdf",
        log:
            "results/logs/tradeoffs/scene_providers.log",
        benchmark:
            "results/benchmarks/tradeoffs/scene_providers.tsv"
        threads: 1
        params:
            spec=P.canonical(TRADEOFFS["scene_providers"]),
        script:
            "../scripts/tradeoff_scene_providers.py"

    ALL_TARGETS.extend(rules.tradeoff_scene_providers.output)


# Map providers against their direct references collision by collision (issue 10): the
# reference runs' recorded collisions replayed through both; the map file is an input.
if "scenes" in config:
    from cohesive.study import map_scenes as MS

    MAP_PAIRS = {s: MS.agreement_pairs(SC, s, TRADEOFFS.get("scene_providers")) for s in SW.SCENES if s in SC}
    MAP_PAIRS = {s: prs for s, prs in MAP_PAIRS.items() if prs}
    MAP_REF_RUNS = [
        f"results/scenes/{s}/runs/{r}_g{i}"
        for s, prs in MAP_PAIRS.items()
        if s != "pair"
        for r in sorted({r for _, r in prs})
        for i in range(len(SC[s]["gammas"]))
    ]

    if MAP_PAIRS:

        rule tradeoff_map_agreement:
            input:
                maps=sorted({f for prs in MAP_PAIRS.values() for p, _ in prs for f in SW.provider_files(SC, p)}),
                pair=["results/scenes/pair/pair.csv"] if "pair" in MAP_PAIRS else [],
                json=[f"{r}.json" for r in MAP_REF_RUNS],
                npz=[f"{r}.npz" for r in MAP_REF_RUNS],
                code=code("tradeoff_map_agreement.py"),
            output:
                table=report(
                    "results/tradeoffs/map_agreement.csv",
                    category="Trade-offs",
                    caption="../report/tradeoff_scene_providers.rst",
                ),
            log:
                "results/logs/tradeoffs/map_agreement.log",
            benchmark:
                "results/benchmarks/tradeoffs/map_agreement.tsv"
            threads: 1
            params:
                cfg=P.canonical(
                    {
                        "material": SC.get("material", {}),
                        "providers": {n: SC["providers"][n] for prs in MAP_PAIRS.values() for pr in prs for n in pr},
                    }
                ),
                pairs=MAP_PAIRS,
            script:
                "../scripts/tradeoff_map_agreement.py"

        ALL_TARGETS.extend(rules.tradeoff_map_agreement.output)
