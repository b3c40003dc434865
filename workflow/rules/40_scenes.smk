# Scenes of the paper's Section 8 (issue 5): pair (Figs. 8-9), clouds (Figs. 11-13),
# channel (Fig. 14).  Active only when the config has a `scenes:` section
# (workflow/schemas/scenes.schema.yaml, docs/scenes.md).  Every provider's ensembles
# (all its gammas) are one job, so editing one provider reruns only its jobs; one job
# per (provider, gamma) cost ~2 s of start-up each (imports, numba cache) for 2-10 s of work.
# fmt: off
# (snakefmt 2.1 re-nests the `if "clouds"` / `if "channel"` blocks below into the `if "pair"`
# block, changing which rules exist: this file is kept out of its formatting)
if "scenes" in config:
    from cohesive.scenes import workflow as SW

    SC = config["scenes"]
    SCENE_THREADS = int(SC.get("threads", 1))

    def _scene_params(scene):
        """The config a scene's jobs depend on (edits rerun them)."""
        keep = {k: SC[k] for k in ("material", "friction_load") if k in SC}
        keep[scene] = SC[scene]
        keep["providers"] = {n: SC["providers"][n] for n in SW.scene_providers(SC, scene)}
        return P.canonical(keep)

    def _run_params(scene):
        """The config one provider's ensembles depend on: its scene without the provider
        list and the snapshot choice, and its own provider (adding a provider reruns nothing else)."""

        def params(wildcards):
            keep = {k: SC[k] for k in ("material", "friction_load") if k in SC}
            keep[scene] = {k: v for k, v in SC[scene].items() if k not in ("providers", "snapshot")}
            keep["providers"] = {wildcards.provider: SC["providers"][wildcards.provider]}
            return P.canonical(keep)

        return params

    def _provider_inputs(wildcards):
        return SW.provider_files(SC, wildcards.provider)

    def _all_provider_inputs(scene):
        return sorted({f for n in SW.scene_providers(SC, scene) for f in SW.provider_files(SC, n)})

    wildcard_constraints:
        provider="|".join(sorted(SC["providers"])) or "NO_PROVIDER",

    rule warm_scenes:
        """Compile the scene engine once into numba's cache before the scene jobs load it
        (no params: the compiled code depends on argument types, not on the config)."""
        input:
            code=code("warm_scenes.py"),
        output:
            "results/.numba/warm_scenes.json",
        log:
            "results/logs/warm_scenes.log",
        benchmark:
            "results/benchmarks/warm_scenes.tsv"
        threads: 1
        script:
            "../scripts/warm_scenes.py"

    # an input of every scene job, as warm_numba's output is of the simulations: the scene jobs
    # import the modules it compiles, so its rerun is theirs anyway.  (As an ancient() input it
    # hid the jobs' own code edits from Snakemake: test_workflow's every-module edit left
    # scene_channel_flow and the sensitivity jobs unscheduled.)
    SCENE_WARM = rules.warm_scenes.output

    if "pair" in SC:

        rule scene_pair:
            input:
                _all_provider_inputs("pair"),
                warm=SCENE_WARM,
                code=code("scene_pair.py"),
            output:
                table=report("results/scenes/pair/pair.csv", category="Scenes", subcategory="pair", caption="../report/scenes.rst"),
                thresholds=report("results/scenes/pair/thresholds.csv", category="Scenes", subcategory="pair", caption="../report/scenes.rst"),
                fig8=report("results/scenes/pair/fig8.png", category="Scenes", subcategory="pair", caption="../report/scenes.rst"),
                fig9=report("results/scenes/pair/fig9.png", category="Scenes", subcategory="pair", caption="../report/scenes.rst"),
                energy="results/scenes/pair/energy.csv",
                impacts="results/scenes/pair/impact_speeds.csv",
                sticking="results/scenes/pair/sticking_speeds.csv",
                impact_figure="results/scenes/pair/impact_speeds.png",
                extra=[f"results/scenes/pair/{f}.{x}" for f in ("fig8", "fig9") for x in ("pdf", "csv")]
                + ["results/scenes/pair/impact_speeds.pdf"],
            params:
                cfg=_scene_params("pair"),
            log:
                "results/logs/scenes/pair.log",
            benchmark:
                "results/benchmarks/scenes/pair.tsv"
            threads: 1
            script:
                "../scripts/scene_pair.py"

        ALL_TARGETS.extend(rules.scene_pair.output)

    if "clouds" in SC:
        CLOUD_RUNS = [(p, i) for p in SW.scene_providers(SC, "clouds") for i in range(len(SC["clouds"]["gammas"]))]

        rule scene_clouds_run:
            input:
                _provider_inputs,
                warm=SCENE_WARM,
                code=code("scene_clouds_run.py"),
            output:
                json=[f"results/scenes/clouds/runs/{{provider}}_g{i}.json" for i in range(len(SC["clouds"]["gammas"]))],
                npz=[f"results/scenes/clouds/runs/{{provider}}_g{i}.npz" for i in range(len(SC["clouds"]["gammas"]))],
            params:
                cfg=_run_params("clouds"),
            log:
                "results/logs/scenes/clouds/{provider}.log",
            benchmark:
                "results/benchmarks/scenes/clouds/{provider}.tsv"
            threads: SCENE_THREADS
            script:
                "../scripts/scene_clouds_run.py"

        rule scene_clouds_summary:
            input:
                json=[f"results/scenes/clouds/runs/{p}_g{i}.json" for p, i in CLOUD_RUNS],
                npz=[f"results/scenes/clouds/runs/{p}_g{i}.npz" for p, i in CLOUD_RUNS],
                closures=_all_provider_inputs("clouds"),
                code=code("scene_clouds_summary.py"),
            output:
                efficiency=report("results/scenes/clouds/efficiency.csv", category="Scenes", subcategory="clouds", caption="../report/scenes.rst"),
                fig11=report("results/scenes/clouds/fig11.png", category="Scenes", subcategory="clouds", caption="../report/scenes.rst"),
                fig12=report("results/scenes/clouds/fig12.png", category="Scenes", subcategory="clouds", caption="../report/scenes.rst"),
                fig13=report("results/scenes/clouds/fig13.png", category="Scenes", subcategory="clouds", caption="../report/scenes.rst"),
                energy="results/scenes/clouds/energy.csv",
                impacts="results/scenes/clouds/impact_speeds.csv",
                sticking="results/scenes/clouds/sticking_speeds.csv",
                impact_figure="results/scenes/clouds/impact_speeds.png",
                extra=[f"results/scenes/clouds/{f}.{x}" for f in ("fig11", "fig12", "fig13") for x in ("pdf", "csv")]
                + ["results/scenes/clouds/impact_speeds.pdf"],
            params:
                cfg=_scene_params("clouds"),
            log:
                "results/logs/scenes/clouds_summary.log",
            benchmark:
                "results/benchmarks/scenes/clouds_summary.tsv"
            threads: 1
            script:
                "../scripts/scene_clouds_summary.py"

        ALL_TARGETS.extend(rules.scene_clouds_summary.output)

    if "channel" in SC:
        CHANNEL_RUNS = [(p, i) for p in SW.scene_providers(SC, "channel")
                        for i in range(len(SC["channel"]["gammas"]))]

        rule scene_channel_flow:
            input:
                warm=SCENE_WARM,
                code=code("scene_channel_flow.py"),
            output:
                npz="results/scenes/channel/flow.npz",
                check="results/scenes/channel/flow_check.csv",
            params:
                cfg=P.canonical({"material": SC.get("material", {}),
                                 "channel": {k: v for k, v in SC["channel"].items() if k != "providers"}}),
            log:
                "results/logs/scenes/channel_flow.log",
            benchmark:
                "results/benchmarks/scenes/channel_flow.tsv"
            threads: 1
            script:
                "../scripts/scene_channel_flow.py"

        rule scene_channel_run:
            input:
                _provider_inputs,
                flow="results/scenes/channel/flow.npz",
                warm=SCENE_WARM,
                code=code("scene_channel_run.py"),
            output:
                json=[f"results/scenes/channel/runs/{{provider}}_g{i}.json" for i in range(len(SC["channel"]["gammas"]))],
                npz=[f"results/scenes/channel/runs/{{provider}}_g{i}.npz" for i in range(len(SC["channel"]["gammas"]))],
            params:
                cfg=_run_params("channel"),
            log:
                "results/logs/scenes/channel/{provider}.log",
            benchmark:
                "results/benchmarks/scenes/channel/{provider}.tsv"
            threads: SCENE_THREADS
            script:
                "../scripts/scene_channel_run.py"

        rule scene_channel_summary:
            input:
                json=[f"results/scenes/channel/runs/{p}_g{i}.json" for p, i in CHANNEL_RUNS],
                npz=[f"results/scenes/channel/runs/{p}_g{i}.npz" for p, i in CHANNEL_RUNS],
                flow="results/scenes/channel/flow.npz",
                closures=_all_provider_inputs("channel"),
                code=code("scene_channel_summary.py"),
            output:
                efficiency=report("results/scenes/channel/efficiency.csv", category="Scenes", subcategory="channel", caption="../report/scenes.rst"),
                fig14=report("results/scenes/channel/fig14.png", category="Scenes", subcategory="channel", caption="../report/scenes.rst"),
                energy="results/scenes/channel/energy.csv",
                impacts="results/scenes/channel/impact_speeds.csv",
                sticking="results/scenes/channel/sticking_speeds.csv",
                impact_figure="results/scenes/channel/impact_speeds.png",
                extra=[f"results/scenes/channel/{f}.{x}" for f in ("fig14",) for x in ("pdf", "csv")]
                + ["results/scenes/channel/impact_speeds.pdf"],
            params:
                cfg=_scene_params("channel"),
            log:
                "results/logs/scenes/channel_summary.log",
            benchmark:
                "results/benchmarks/scenes/channel_summary.tsv"
            threads: 1
            script:
                "../scripts/scene_channel_summary.py"

        ALL_TARGETS.extend(rules.scene_channel_summary.output)
        ALL_TARGETS.extend(rules.scene_channel_flow.output)

    # One factor at a time from each scene's baseline (issue 12): one job per scene runs its
    # baseline and every variant (they depend on the same config), paired seeds;
    # results/scenes/sensitivity.csv.
    if "sensitivity" in SC:
        from cohesive.study import sensitivity as SS

        SENS_SCENES = [s for s in SW.SCENES if s in SC]
        SENS_PROVIDER = SS.settings(SC)["provider"]

        def _sens_params(wildcards):
            keep = {k: SC[k] for k in ("material", "friction_load", "sensitivity") if k in SC}
            keep[wildcards.scene] = SC[wildcards.scene]
            keep["providers"] = {SENS_PROVIDER: SC["providers"][SENS_PROVIDER]}
            return P.canonical(keep)

        def _sens_inputs(wildcards):
            inp = {"closures": SW.provider_files(SC, SENS_PROVIDER)}
            if wildcards.scene == "channel":
                inp["flow"] = "results/scenes/channel/flow.npz"
            return inp

        rule scene_sensitivity_run:
            input:
                unpack(_sens_inputs),
                warm=SCENE_WARM,
                code=code("scene_sensitivity_run.py"),
            output:
                json="results/scenes/sensitivity/{scene}.json",
            params:
                cfg=_sens_params,
            wildcard_constraints:
                scene="|".join(SW.SCENES),
            log:
                "results/logs/scenes/sensitivity/{scene}.log",
            benchmark:
                "results/benchmarks/scenes/sensitivity/{scene}.tsv"
            threads: SCENE_THREADS
            script:
                "../scripts/scene_sensitivity_run.py"

        rule scene_sensitivity:
            input:
                json=[f"results/scenes/sensitivity/{s}.json" for s in SENS_SCENES],
                code=code("scene_sensitivity.py"),
            output:
                table="results/scenes/sensitivity.csv",
            log:
                "results/logs/scenes/sensitivity.log",
            benchmark:
                "results/benchmarks/scenes/sensitivity.tsv"
            threads: 1
            script:
                "../scripts/scene_sensitivity.py"

        ALL_TARGETS.extend(rules.scene_sensitivity.output)
# fmt: on
