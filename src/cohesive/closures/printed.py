"""The paper's printed fits (Kosinski & Hoffmann 2011) as :class:`Closure` objects: the one place they live.

* Eq. 34: J_c/(v0 gamma A^2) = C Pi1^p1 Pi2^p2 Pi3^p3, printed with two
  readings of the exponents of Pi1 and Pi2 (reading A: Pi1^0.6172
  Pi2^0.3706; reading B: Pi1^0.3706 Pi2^0.6172);
* Eq. 37: e_m = C exp(k X) Y^p.

Their validity is the printed range of the study (docs/model.md §6), defined
with the groups themselves: :data:`cohesive.physics.groups.PRINTED_RANGES_34`
over (Pi1, Pi2, Pi3), :data:`cohesive.physics.groups.PRINTED_RANGES_37` over
(X, Y).  Used by the providers (``printed:<name>`` closure references) and
the paper-comparison table.
"""
from __future__ import annotations

from cohesive.closures.model import Closure
from cohesive.physics.groups import PRINTED_RANGES_34, PRINTED_RANGES_37
#: closure references of the form "printed:<name>" name these fits
PRINTED = "printed:"

_SOURCE = "Kosinski & Hoffmann 2011"


def _eq34(name, p1, p2):
    return Closure(name=name, target="J_c", form="power", scale="paper", inputs=("Pi1", "Pi2", "Pi3"),
                   parameters=(("C", 269.5), ("p_Pi1", p1), ("p_Pi2", p2), ("p_Pi3", -0.2529)),
                   validity=PRINTED_RANGES_34, metadata={"source": f"{_SOURCE}, Eq. 34"})


def paper_closures() -> list:
    """The paper's printed fits: eq34_reading_A, eq34_reading_B, eq37_printed (validity = printed ranges)."""
    eq37 = Closure(name="eq37_printed", target="e_m", form="exp", scale="none", inputs=("X", "Y"),
                   parameters=(("C", 0.8957), ("k", -0.7206), ("p", -0.007465)), validity=PRINTED_RANGES_37,
                   metadata={"source": f"{_SOURCE}, Eq. 37"})
    return [_eq34("eq34_reading_A", 0.6172, 0.3706), _eq34("eq34_reading_B", 0.3706, 0.6172), eq37]


def printed_closure(name: str) -> Closure:
    """The printed fit ``name`` (without the ``printed:`` prefix).

    Raises
    ------
    KeyError
        Naming the allowed ``printed:<name>`` references.
    """
    found = {c.name: c for c in paper_closures()}
    if name not in found:
        raise KeyError(f"closure {PRINTED + name!r} is unknown; allowed: {[PRINTED + n for n in sorted(found)]}")
    return found[name]
