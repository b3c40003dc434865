"""config/README.md is generated from the schema and current; the schema's defaults are the code's."""
import inspect
import subprocess
import sys
from pathlib import Path

import yaml

from cohesive.closures import ClosureSpec
from cohesive.integrator import collide_batch

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())


def test_config_readme_is_current():
    r = subprocess.run([sys.executable, str(ROOT / "tools/config_docs.py"), "--check"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_every_schema_key_is_in_the_readme():
    text = (ROOT / "config/README.md").read_text()
    for block in ("simulation", "integrator", "studies", "closures", "scenes", "tradeoffs", "figures"):
        assert f"| `{block}` |" in text, block
    for key in SCHEMA["properties"]["closures"]["additionalProperties"]["properties"]:
        assert f"| `closures.<name>.{key}` |" in text, key


def test_schema_defaults_are_the_codes_defaults():
    props = SCHEMA["properties"]["closures"]["additionalProperties"]["properties"]
    spec = ClosureSpec.from_config("x", {"target": "J_c", "form": "power", "inputs": ["Pi1"]})
    direct = ClosureSpec("x", "J_c", "power", ("Pi1",), "paper", "log", "impulse")
    for key in ("order", "cv_folds", "bootstrap", "seed", "degrees"):
        for got in (getattr(spec, key), getattr(direct, key)):
            assert (list(got) if isinstance(got, tuple) else got) == props[key]["default"], key


def test_closure_defaults_are_read_from_the_packaged_schema(monkeypatch):
    """ClosureSpec holds no copy of the defaults: a changed schema default changes the spec's."""
    from cohesive.closures import spec as S

    changed = dict(S._closure_defaults(), order=7, degrees=[2, 5])
    monkeypatch.setattr(S, "_closure_defaults", lambda: changed)
    got = ClosureSpec.from_config("x", {"target": "J_c", "form": "series", "inputs": ["kappa"]})
    assert (got.order, got.degrees) == (7, (2, 5))


def test_workflow_schemas_are_the_packaged_ones():
    """workflow/schemas/ (Snakemake's validate) links to the schemas shipped in the package."""
    from importlib.resources import files

    for name in ("config.schema.yaml", "scenes.schema.yaml"):
        shipped = Path(str(files("cohesive") / "schemas" / name))
        assert (ROOT / "workflow" / "schemas" / name).resolve() == shipped.resolve(), name
    sig = inspect.signature(collide_batch).parameters
    for key, node in SCHEMA["properties"]["integrator"]["properties"].items():
        if "default" in node:
            assert sig[key].default == node["default"], key


def _undescribed(node, schema, base, key, out):
    """Keys below ``node`` (properties, <name> entries, list items) without a description, $refs followed."""
    node, base = schema.resolve(node, base)
    if not isinstance(node, dict):
        return
    for name, sub in node.get("properties", {}).items():
        k = f"{key}.{name}" if key else name
        if not schema.resolve(sub, base)[0].get("description"):
            out.append(k)
        _undescribed(sub, schema, base, k, out)
    for sub, k in ((node.get("additionalProperties"), f"{key}.<name>"), (node.get("items"), f"{key}[]")):
        if isinstance(sub, dict):
            _undescribed(sub, schema, base, k, out)


def test_every_schema_key_has_a_description():
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        import config_docs
    finally:
        sys.path.pop(0)
    schema = config_docs.Schema(config_docs.SCHEMA)
    missing = []
    _undescribed(schema.root, schema, config_docs.SCHEMA, "", missing)
    assert not missing, f"schema keys without a description: {missing}"
    # the check itself sees a key without one
    probe = []
    _undescribed({"properties": {"a": {"type": "integer"}}}, schema, config_docs.SCHEMA, "", probe)
    assert probe == ["a"]
