"""Providers from config mappings: the one table from config kind to provider class."""
from __future__ import annotations

from cohesive.physics.validation import InputError
from cohesive.providers.closure import CLOSURE_KINDS, ClosureProvider
from cohesive.providers.fixed import FixedOutcome
from cohesive.providers.integrated import DirectIntegrator, NoCohesion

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
        ``{"kind": "consistent", "e_m": PATH, "impulse": PATH_J_eff, ...}``
        (``kind: closure`` takes either impulse target; a PATH may be
        ``printed:<name>`` for the paper's own fits); the remaining keys are
        the dataclass fields.
    name : str
        The provider's label.

    Returns
    -------
    FixedOutcome, NoCohesion, DirectIntegrator or ClosureProvider

    Raises
    ------
    cohesive.physics.validation.InputError
        On an unknown kind or key, or a closure of the wrong target.
    """
    cfg = dict(config)
    kind = cfg.pop("kind", None)
    if kind in CLOSURE_KINDS:
        return ClosureProvider.from_config(kind, cfg, name=name)
    if kind not in FIELD_KINDS:
        raise InputError(f"provider kind = {kind!r} is unknown; allowed: {sorted(FIELD_KINDS) + sorted(CLOSURE_KINDS)}")
    cls = FIELD_KINDS[kind]
    fields = set(cls.__dataclass_fields__) - {"name"}
    unknown = sorted(set(cfg) - fields)
    if unknown:
        raise InputError(f"provider {kind!r}: unknown key(s) {unknown}; allowed: {sorted(fields)}")
    return cls(**cfg, name=name)
