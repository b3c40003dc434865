"""``cohesive scene clouds|pair|channel``: flags reach the scene, the JSON summary, errors."""
import json
from pathlib import Path

import numpy as np
import pytest

from cohesive.cli import main
from cohesive.hardsphere import friction_load_code
from cohesive.scenes.clouds import CloudsScene, run_clouds
from cohesive.providers import make_provider
from cohesive.scenes.pair import PairScene, agglomeration_threshold
from cohesive.scenes.system import CollisionModel, Domain, ParticleSystem

CONFIG = Path(__file__).resolve().parents[1] / "config" / "config.yaml"
KEYS = {"n_particles", "n_collisions", "n_agglomerations", "efficiency", "wall_time_s"}
NET = friction_load_code("net")  # config/config.yaml: scenes.friction_load
SMALL_CLOUDS = ("--particles-per-cloud", "64", "--size", "0.08", "0.08", "0.08", "--gap", "0.02", "--t-end", "3")


def scene(capsys, *args):
    rc = main(["scene", *args, "--config", str(CONFIG)])
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_clouds_flags_reach_the_scene_and_the_summary_counts_the_whole_run(capsys, tmp_path):
    out = tmp_path / "clouds.json"
    rc, _, err = scene(capsys, "clouds", *SMALL_CLOUDS, "--gamma", "0.37", "--seed", "7", "--out", str(out))
    assert rc == 0, err
    s = json.loads(out.read_text())
    assert KEYS <= set(s) and s["scene"] == "clouds" and s["provider"] == "direct" and s["threads"] == 1
    # the same run through the library, with the flags' values (config/config.yaml for the rest)
    direct = make_provider({"kind": "direct", "impulse": "paper"}, name="direct")
    lib = run_clouds(CloudsScene(n_per_cloud=64, size=(0.08, 0.08, 0.08), gap=0.02, t_end=3.0, t_efficiency=3.0,
                                 snapshots=(), friction_load=NET), direct, 0.37, 7)
    rec = lib["record"]
    pp = rec.particle_mask()
    assert s["n_particles"] == 128 and s["n_collisions"] == int(pp.sum()) > 0
    assert s["n_agglomerations"] == int(rec.agglomerated[pp].sum())
    assert s["efficiency"] == pytest.approx(s["n_agglomerations"] / s["n_collisions"], rel=0, abs=0)
    assert s["particles_end"] == 128 - s["n_agglomerations"]  # every agglomeration merges two spheres into one
    assert 0 < s["wall_time_s"] < 60 and abs(s["momentum_error"]) < 1e-12


def test_pair_agglomerates_below_the_threshold_and_rebounds_above(capsys):
    U = agglomeration_threshold(PairScene(friction_load=NET), make_provider({"kind": "direct", "impulse": "paper"},
                                                                            name="direct"), 0.37)
    assert np.isfinite(U)
    for speed, agg in ((0.5 * U, 1), (2.0 * U, 0)):
        rc, out, err = scene(capsys, "pair", "--speed", repr(speed), "--gamma", "0.37")
        assert rc == 0, err
        s = json.loads(out)
        assert KEYS <= set(s) and s["n_particles"] == 2 and s["n_collisions"] == 1
        assert s["n_agglomerations"] == agg and s["efficiency"] == agg and s["U_init"] == speed


def test_channel_runs_from_the_command_line(capsys):
    rc, out, err = scene(capsys, "channel", "--particles", "32", "--size", "0.064", "0.16", "0.064",
                         "--spin-up", "0", "--t-end", "20", "--dt", "1", "--gamma", "0.0148")
    assert rc == 0, err
    s = json.loads(out)
    assert KEYS <= set(s) and s["n_particles"] == 32 and s["wall_collisions"] >= 0
    assert s["n_collisions"] >= s["n_agglomerations"] >= 0 and s["mass_error"] < 1e-12


@pytest.mark.parametrize("args, message", [
    (("clouds", "--provider", "nope"), "--provider 'nope' is not in scenes.providers"),
    (("clouds", "--threads", "0"), "--threads 0; allowed: 1.."),
    (("clouds", "--particles-per-cloud", "0"), "n_per_cloud = 0"),
    (("pair", "--speed", "-1"), "--speed -1.0"),
    (("clouds", "--gamma", "-0.1"), "--gamma -0.1"),
])
def test_bad_flags_name_what_was_typed(capsys, args, message):
    rc, _, err = scene(capsys, *args)
    assert rc == 2 and message in err


def test_missing_config_and_missing_closure_files_are_clear_errors(capsys, tmp_path):
    rc = main(["scene", "clouds", "--config", str(tmp_path / "none.yaml")])
    assert rc == 2 and "none.yaml: no such file" in capsys.readouterr().err
    cfg = tmp_path / "c.yaml"
    cfg.write_text("scenes:\n  providers:\n    fit: {kind: closure, e_m: missing/em.json, impulse: missing/j.json}\n"
                   "  clouds: {gammas: [0.37]}\n")
    rc = main(["scene", "clouds", "--config", str(cfg), "--provider", "fit"])
    assert rc == 2 and "reads missing/em.json" in capsys.readouterr().err


def test_progress_blocks_give_the_same_run():
    """ParticleSystem.run with a progress callback advances block by block: same states and collisions."""
    rng = np.random.default_rng(3)
    pos = np.stack([np.arange(40) * 0.011, rng.uniform(0, 0.002, 40), np.zeros(40)], axis=1)
    vel = rng.normal(0, 0.01, (40, 3))
    out = []
    for progress in (None, []):
        model = CollisionModel.fixed(0.8, friction=0.1)
        s = ParticleSystem(pos, vel, 0.005, 1000.0, Domain(), model)
        s.run(5.0, 0.01, progress=None if progress is None else progress.append)
        out.append((s.pos.copy(), s.record, progress))
    (p1, r1, _), (p2, r2, seen) = out
    assert len(seen) == 100 and seen[-1] == pytest.approx(5.0) and np.all(np.diff(seen) > 0)
    assert np.array_equal(p1, p2) and len(r1) == len(r2) > 10
    assert np.array_equal(r1.i, r2.i) and np.array_equal(r1.j, r2.j) and np.allclose(r1.t, r2.t, rtol=1e-14, atol=0)
