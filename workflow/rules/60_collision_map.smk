# The collision map (issue 10, docs/collision_map.md): one map per (dissipation,
# break point) named in config, built from the integrator and validated on fresh
# random points; then one validation table and error map for all of them.
CMAP = config.get("collision_map")

if CMAP:
    CMAP_STEMS = [f"{m['dissipation']}_{m['break_point']}" for m in CMAP["maps"]]

    wildcard_constraints:
        stem="|".join(CMAP_STEMS),

    rule collision_map:
        input:
            warm=rules.warm_numba.output,
            code=code("collision_map_build.py"),
        output:
            map="results/collision_map/{stem}.npz",
            points="results/collision_map/{stem}.validation.parquet",
            table="results/collision_map/{stem}.validation.csv",
        log:
            "results/logs/collision_map/{stem}.log",
        benchmark:
            "results/benchmarks/collision_map/{stem}.tsv"
        threads: int(CMAP.get("threads", 2))
        params:
            spec=P.canonical({k: v for k, v in CMAP.items() if k != "maps"}),
        script:
            "../scripts/collision_map_build.py"

    rule collision_map_validation:
        input:
            maps=expand("results/collision_map/{stem}.npz", stem=CMAP_STEMS),
            points=expand("results/collision_map/{stem}.validation.parquet", stem=CMAP_STEMS),
            tables=expand("results/collision_map/{stem}.validation.csv", stem=CMAP_STEMS),
            code=code("collision_map_figure.py"),
        output:
            table=report(
                "results/collision_map/validation.csv", category="Collision map", caption="../report/collision_map.rst"
            ),
            png=report(
                "results/collision_map/errors.png", category="Collision map", caption="../report/collision_map.rst"
            ),
            pdf="results/collision_map/errors.pdf",
            data="results/collision_map/errors.csv",
        log:
            "results/logs/collision_map/validation.log",
        benchmark:
            "results/benchmarks/collision_map/validation.tsv"
        threads: 1
        params:
            stems=CMAP_STEMS,
            boxes=P.canonical(config["studies"]),
        script:
            "../scripts/collision_map_figure.py"

    if CMAP_CLOSURE_STEM:

        rule collision_map_closures:
            """The map beside the fitted closures of one study (closure `map` in closure_metrics.csv)."""
            input:
                map=f"results/collision_map/{CMAP_CLOSURE_STEM}.npz",
                points="results/{study}/points.parquet",
                json=expand("results/closures/{{study}}/{closure}.json", closure=CLOSURES),
                predictions=expand("results/closures/{{study}}/{closure}.predictions.parquet", closure=CLOSURES),
                code=code("collision_map_closures.py"),
            output:
                metrics="results/closures/{study}/map.metrics.csv",
                png=report(
                    "results/figures/parity/{study}/map.png",
                    category="Parity plots",
                    subcategory="{study}",
                    caption="../report/parity.rst",
                ),
            log:
                "results/logs/collision_map/closures_{study}.log",
            benchmark:
                "results/benchmarks/collision_map/closures_{study}.tsv"
            threads: 1
            script:
                "../scripts/collision_map_closures.py"

        ALL_TARGETS.extend(expand("results/figures/parity/{study}/map.png", study=STUDIES))
        ALL_TARGETS.extend(expand("results/collision_map/{stem}.npz", stem=CMAP_STEMS))
        ALL_TARGETS.extend(rules.collision_map_validation.output)


# Share of the scenes' recorded collisions inside each map's domain (issue 10, item 1).
if CMAP and "scenes" in config:
    COVERAGE_RUNS = [
        f"results/scenes/{s}/runs/{p}_g{i}"
        for s in ("clouds", "channel")
        if s in SC
        for p in SW.scene_providers(SC, s)
        for i in range(len(SC[s]["gammas"]))
    ]

    rule collision_map_coverage:
        """Share of the scenes' recorded collisions inside each map's domain."""
        input:
            maps=expand("results/collision_map/{stem}.npz", stem=CMAP_STEMS),
            pair=["results/scenes/pair/pair.csv"] if "pair" in SC else [],
            json=[f"{r}.json" for r in COVERAGE_RUNS],
            npz=[f"{r}.npz" for r in COVERAGE_RUNS],
            code=code("collision_map_coverage.py"),
        output:
            table=report(
                "results/collision_map/scene_coverage.csv",
                category="Collision map",
                caption="../report/collision_map.rst",
            ),
        log:
            "results/logs/collision_map/scene_coverage.log",
        benchmark:
            "results/benchmarks/collision_map/scene_coverage.tsv"
        threads: 1
        params:
            material=P.canonical(SC.get("material", {})),
            stems=CMAP_STEMS,
        script:
            "../scripts/collision_map_coverage.py"

    ALL_TARGETS.extend(rules.collision_map_coverage.output)
