"""Bad configs are rejected with an error naming the offending key (schema or check_config)."""
import copy
import re
from pathlib import Path

import pytest
import yaml

from cohesive.study.snakefile import validate_config

ROOT = Path(__file__).resolve().parents[1]
GOOD = yaml.safe_load(open(ROOT / "config" / "test.yaml"))


def test_shipped_configs_are_valid():
    for name in ("config.yaml", "test.yaml"):
        validate_config(yaml.safe_load(open(ROOT / "config" / name)))


def test_full_study_overlay_is_valid_and_only_enlarges():
    """config/full.yaml, deep-merged over config.yaml as Snakemake does with two --configfile
    files, is a valid config that runs at least as many seeds, points and seconds."""
    from snakemake.utils import update_config

    base = yaml.safe_load(open(ROOT / "config" / "config.yaml"))
    full = copy.deepcopy(base)
    update_config(full, yaml.safe_load(open(ROOT / "config" / "full.yaml")))
    validate_config(full)
    b, f = base["scenes"], full["scenes"]
    assert full["tradeoffs"]["extremes"]["size"] > base["tradeoffs"]["extremes"]["size"]
    for scene in ("clouds", "channel"):
        assert f[scene]["seeds"] > b[scene]["seeds"]
        assert f["sensitivity"][scene]["seeds"] >= b["sensitivity"][scene]["seeds"]
        assert set(b[scene]["gammas"]) <= set(f[scene]["gammas"])
    assert f["channel"]["t_end"] > b["channel"]["t_end"]
    # the overlay changes sizes only: every other key is the default's
    assert f["providers"] == b["providers"] and f["clouds"]["n_per_cloud"] == b["clouds"]["n_per_cloud"]


def edit(path, value):
    cfg = copy.deepcopy(GOOD)
    *parents, last = path
    node = cfg
    for p in parents:
        node = node[p]
    if value is DELETE:
        del node[last]
    else:
        node[last] = value
    return cfg


DELETE = object()
IMP = ("studies", "tiny", "impulse")
JC = ("closures", "jc_power")

BAD = {
    "unknown top-level key": (("extra",), 1, "extra"),
    "unknown study key": (("studies", "tiny", "colour"), "red", "colour"),
    "unknown closure key": (JC + ("weights",), [1], "weights"),
    "size as string": (IMP + ("size",), "48", "size"),
    "size zero": (IMP + ("size",), 0, "size"),
    "range as YAML string": (IMP + ("ranges", "Pi1"), ["1.67e5", 1.2e6], "Pi1"),
    "inverted range": (IMP + ("ranges", "Pi1"), [1.2e6, 1.67e5], "studies.tiny.impulse.ranges.Pi1"),
    "empty range": (IMP + ("ranges", "Pi3"), [162, 162], "studies.tiny.impulse.ranges.Pi3"),
    "non-positive range": (IMP + ("ranges", "Pi2"), [0, 1e13], "Pi2"),
    "missing Pi3": (IMP + ("ranges", "Pi3"), DELETE, "Pi3"),
    "unknown group": (IMP + ("ranges", "Pi4"), [1, 2], "Pi4"),
    "unknown sampler": (("studies", "tiny", "sampler"), "halton", "halton"),
    "unknown form": (JC + ("form",), "spline", "spline"),
    "unknown target": (JC + ("target",), "J_n", "J_n"),
    "unknown input": (JC + ("inputs",), ["Pi1", "Pi9"], "Pi9"),
    "chunk size zero": (("simulation", "chunk_size"), 0, "chunk_size"),
    "inverted bounds": (JC + ("bounds",), {"C": [10.0, 1.0]}, "closures.jc_power.bounds.C"),
    "bounds of unknown parameter": (JC + ("bounds",), {"p_Pi7": [0, 1]}, "closures.jc_power.bounds.p_Pi7"),
    "exp with three inputs": (("closures", "em_exp", "inputs"), ["X", "Y", "kappa"], "closures.em_exp.inputs"),
    "v_stick with a v0 input": (("closures", "vstick_power", "inputs"), ["Pi1", "Pi2"],
                                "closures.vstick_power.inputs"),
    "inverted where": (("closures", "em_series", "where"), {"kappa": [0.05, 0.0]}, "closures.em_series.where.kappa"),
    "wrong scale for target": (JC + ("scale",), "hertz_time", "closures.jc_power.scale"),
    "inverted figure gamma": (("figures", "gamma"), {"min": 1.0, "max": 0.5, "n": 5}, "figures.gamma"),
    "missing studies": (("studies",), DELETE, "studies"),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_config_names_the_key(name):
    path, value, key = BAD[name]
    cfg = edit(path, value)
    with pytest.raises(Exception) as exc:
        validate_config(cfg)
    assert key in str(exc.value), f"{name}: {exc.value}"


def test_restitution_closure_needs_restitution_block():
    cfg = edit(("studies", "tiny", "restitution"), DELETE)
    with pytest.raises(ValueError, match="closures.em_exp.*studies.tiny"):
        validate_config(cfg)


def test_scenes_doc_shows_the_shipped_scenes_config():
    """docs/scenes.md section 9 prints config/config.yaml's scenes section (it had drifted: dt, seeds, providers)."""
    doc = (ROOT / "docs" / "scenes.md").read_text()
    block = re.search(r"```yaml\n(scenes:\n.*?)```", doc, re.S).group(1)
    shipped = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["scenes"]
    assert yaml.safe_load(block)["scenes"] == shipped
