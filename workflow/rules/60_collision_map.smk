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
        output:
            map="results/collision_map/{stem}.npz",
            points="results/collision_map/{stem}.validation.parquet",
            table="results/collision_map/{stem}.validation.csv",
        params:
            spec=P.canonical({k: v for k, v in CMAP.items() if k != "maps"}),
            code=SIM_HASH,
        log:
            "results/logs/collision_map/{stem}.log",
        benchmark:
            "results/benchmarks/collision_map/{stem}.tsv"
        threads: int(CMAP.get("threads", 2))
        script:
            "../scripts/collision_map_build.py"

    rule collision_map_validation:
        input:
            maps=expand("results/collision_map/{stem}.npz", stem=CMAP_STEMS),
            points=expand("results/collision_map/{stem}.validation.parquet", stem=CMAP_STEMS),
            tables=expand("results/collision_map/{stem}.validation.csv", stem=CMAP_STEMS),
        output:
            table=report("results/collision_map/validation.csv", category="Collision map", caption="../report/collision_map.rst"),
            png=report("results/collision_map/errors.png", category="Collision map", caption="../report/collision_map.rst"),
            pdf="results/collision_map/errors.pdf",
            data="results/collision_map/errors.csv",
        params:
            stems=CMAP_STEMS,
            boxes=P.canonical(config["studies"]),
            code=FIG_HASH,
        log:
            "results/logs/collision_map/validation.log",
        benchmark:
            "results/benchmarks/collision_map/validation.tsv"
        threads: 1
        script:
            "../scripts/collision_map_figure.py"

    ALL_TARGETS.extend(expand("results/collision_map/{stem}.npz", stem=CMAP_STEMS))
    ALL_TARGETS.extend(rules.collision_map_validation.output)
