# Designs and soft-sphere simulations, in chunks of config["simulation"]["chunk_size"] points.


rule warm_numba:
    """Compile the integrator once into numba's cache before the parallel jobs load it."""
    input:
        code=code("warm_numba.py"),
    output:
        "results/.numba/warm.json",
    log:
        "results/logs/warm_numba.log",
    benchmark:
        "results/benchmarks/warm_numba.tsv"
    threads: 1
    params:
        integrator=INTEGRATOR,
    script:
        "../scripts/warm_numba.py"


rule design:
    """Design points of one study (Pi groups, dimensional inputs, g, beta)."""
    input:
        code=code("design.py"),
    output:
        "results/{study}/design.parquet",
    log:
        "results/logs/design/{study}.log",
    benchmark:
        "results/benchmarks/design/{study}.tsv"
    threads: 1
    params:
        study=lambda wc: P.canonical(config["studies"][wc.study]),
    script:
        "../scripts/design.py"


rule simulate_chunk:
    """One chunk of design points through collide_batch (with the gamma = 0 partner, or e_m from the map)."""
    input:
        design="results/{study}/design.parquet",
        warm=rules.warm_numba.output,
        # studies.<name>.e_m_from: map -- the collision map (else nothing)
        e_m_map=lambda wc: [m for m in [P.e_m_map(config, wc.study)] if m],
        code=code("simulate_chunk.py"),
    output:
        "results/{study}/chunks/{chunk}.parquet",
    log:
        "results/logs/simulate/{study}/{chunk}.log",
    benchmark:
        "results/benchmarks/simulate/{study}/{chunk}.tsv"
    threads: SIM_THREADS
    params:
        chunk_size=config["simulation"]["chunk_size"],
        integrator=INTEGRATOR,
    script:
        "../scripts/simulate_chunk.py"


rule combine_chunks:
    """All chunks of a study in point order: points.parquet and points.csv."""
    input:
        chunks=lambda wc: expand(
            "results/{study}/chunks/{chunk}.parquet",
            study=wc.study,
            chunk=range(P.n_chunks(config, wc.study)),
        ),
        code=code("combine_chunks.py"),
    output:
        parquet="results/{study}/points.parquet",
        csv=report(
            "results/{study}/points.csv",
            category="Simulations",
            subcategory="{study}",
            caption="../report/points.rst",
        ),
    log:
        "results/logs/combine/{study}.log",
    benchmark:
        "results/benchmarks/combine/{study}.tsv"
    threads: 1
    script:
        "../scripts/combine_chunks.py"


rule thresholds:
    """Sticking threshold v_stick of the first impulse points of a study (bisection in v0)."""
    input:
        design="results/{study}/design.parquet",
        warm=rules.warm_numba.output,
        code=code("thresholds.py"),
    output:
        parquet="results/{study}/thresholds.parquet",
        csv="results/{study}/thresholds.csv",
    log:
        "results/logs/thresholds/{study}.log",
    benchmark:
        "results/benchmarks/thresholds/{study}.tsv"
    threads: 2
    params:
        settings=P.canonical(config.get("thresholds", {})),
        integrator=INTEGRATOR,
    script:
        "../scripts/thresholds.py"


ALL_TARGETS.extend(expand("results/{study}/points.parquet", study=STUDIES))
