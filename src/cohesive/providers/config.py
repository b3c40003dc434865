"""Providers from config mappings: the one table from config kind to provider class."""
from __future__ import annotations

from cohesive.physics.validation import InputError
from cohesive.providers.closure import CLOSURE_KINDS, ClosureProvider, closure_files
from cohesive.providers.fixed import FixedOutcome
from cohesive.providers.integrated import DirectIntegrator, NoCohesion
from cohesive.providers.map import MapProvider, map_files

#: config kinds built from their dataclass fields (closure kinds: :data:`CLOSURE_KINDS`)
FIELD_KINDS = {"none": NoCohesion, "direct": DirectIntegrator, "fixed": FixedOutcome}


def make_provider(config: dict, name: str = ""):
    """A provider from a config mapping (e.g. one entry of ``scenes.providers``).

    Parameters
    ----------
    config : dict
        ``{"kind": "fixed", "e_m": 0.9, "J_c": 0.0}`` (constant outcome),
        ``{"kind": "none", "restitution": 1.0}``,
        ``{"kind": "none"}`` (e_m from the integrator),
        ``{"kind": "direct", "impulse": "consistent", "method": "default", ...}``,
        ``{"kind": "paper", "e_m": PATH, "impulse": PATH_J_c, "v_stick": PATH}``,
        ``{"kind": "consistent", "e_m": PATH, "impulse": PATH_J_eff, ...}``,
        ``{"kind": "map", "file": PATH_NPZ, "impulse": "paper"}`` (the
        collision map; ``impulse: consistent`` for J_eff)
        (``kind: closure`` takes either impulse target; a PATH may be
        ``printed:<name>`` for the paper's own fits); the remaining keys are
        the dataclass fields.
    name : str
        The provider's label.

    Returns
    -------
    FixedOutcome, NoCohesion, DirectIntegrator, ClosureProvider or MapProvider

    Raises
    ------
    cohesive.physics.validation.InputError
        On an unknown kind or key, a closure of the wrong target or a
        missing map file.
    """
    cfg = dict(config)
    kind = cfg.pop("kind", None)
    if kind in CLOSURE_KINDS:
        return ClosureProvider.from_config(kind, cfg, name=name)
    if kind == "map":
        return MapProvider.from_config(cfg, name=name)
    if kind not in FIELD_KINDS:
        allowed = sorted(FIELD_KINDS) + sorted(CLOSURE_KINDS) + ["map"]
        raise InputError(f"provider kind = {kind!r} is unknown; allowed: {allowed}")
    cls = FIELD_KINDS[kind]
    fields = set(cls.__dataclass_fields__) - {"name"}
    unknown = sorted(set(cfg) - fields)
    if unknown:
        raise InputError(f"provider {kind!r}: unknown key(s) {unknown}; allowed: {sorted(fields)}")
    return cls(**cfg, name=name)


def provider_files(spec) -> list:
    """The files a provider's config mapping reads (closure JSONs, the map file): a rule's inputs."""
    return closure_files(spec) + map_files(spec)
