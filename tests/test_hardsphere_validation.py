"""Bad input to the hard-sphere wrappers gets an InputError naming the
parameter and its allowed range."""
from __future__ import annotations

import numpy as np
import pytest

from cohesive.hardsphere import collide_pair, collide_wall, merge
from cohesive.physics.validation import InputError
from hardsphere_reference import sphere_mass

R = 5e-3
M = sphere_mass(R)
PAIR = dict(x1=[0, 0, 0], v1=[0.1, 0, 0], w1=[0, 0, 0], r1=R, m1=M,
            x2=[2 * R, 0, 0], v2=[-0.1, 0, 0], w2=[0, 0, 0], r2=R, m2=M, e_m=0.9, f=0.15, J_c=0.0)
WALL = dict(v=[0.1, -1.0, 0], w=[0, 0, 0], r=R, m=M, n_wall=[0, -1, 0], e_m=0.9, f=0.15, J_c_comp=0.0, J_c_rec=0.0)


@pytest.mark.parametrize(
    "key, value, words",
    [
        ("v1", [-0.1, 0, 0], ["not approaching", "n.(v1 - v2) > 0"]),
        ("v2", [0.1, 0, 0], ["not approaching"]),  # grazing: n.G0 = 0
        ("f", -0.1, ["f", "f >= 0"]),
        ("e_m", 1.2, ["e_m", "0.0 <= e_m <= 1.0"]),
        ("e_m", -0.01, ["e_m", "0.0 <= e_m <= 1.0"]),
        ("e_m", float("nan"), ["e_m", "not finite"]),
        ("J_c", float("nan"), ["J_c", "allowed"]),
        ("J_c", -np.inf, ["J_c", "allowed"]),
        ("J_c", -1.0, ["J_c", "superelastic", "allowed"]),
        ("r1", 0.0, ["r1", "r1 > 0"]),
        ("r2", -1e-3, ["r2", "r2 > 0"]),
        ("m1", 0.0, ["m1", "m1 > 0"]),
        ("m2", float("inf"), ["m2", "not finite"]),
        ("w1", [0, float("nan"), 0], ["w1", "not finite"]),
        ("x2", [0, 0, 0], ["x2 - x1", "|x2 - x1| > 0"]),
        ("v1", [0.1, 0.0], ["v1", "3-vector"]),
    ],
)
def test_pair_rejects(key, value, words):
    with pytest.raises(InputError) as err:
        collide_pair(**dict(PAIR, **{key: value}))
    for word in words:
        assert word in str(err.value)


@pytest.mark.parametrize(
    "key, value, words",
    [
        ("v", [0.1, 1.0, 0], ["not approaching", "v.n_wall > 0"]),
        ("n_wall", [0, 0, 0], ["n_wall", "|n_wall| > 0"]),
        ("f", -1.0, ["f >= 0"]),
        ("e_m", 2.0, ["e_m", "<= 1.0"]),
        ("r", float("nan"), ["r", "not finite"]),
        ("m", -1.0, ["m > 0"]),
        ("J_c_comp", np.inf, ["J_c_comp", "finite"]),
        ("J_c_rec", float("nan"), ["J_c_rec"]),
        ("J_c_rec", -1.0, ["superelastic", "allowed"]),
    ],
)
def test_wall_rejects(key, value, words):
    with pytest.raises(InputError) as err:
        collide_wall(**dict(WALL, **{key: value}))
    for word in words:
        assert word in str(err.value)


def test_pair_accepts_infinite_cohesion_and_the_superelastic_edge():
    assert collide_pair(**dict(PAIR, J_c=np.inf))[4] is True
    m_eff = M / 2
    v1, _, v2, _, agg = collide_pair(**dict(PAIR, J_c=-(1 - 0.9) * m_eff * 0.2))
    assert not agg
    assert v1[0] - v2[0] == pytest.approx(-0.2, rel=1e-12)  # e_eff = 1


def test_merge_rejects_coincident_centres():
    with pytest.raises(InputError, match=r"\|x2 - x1\| > 0"):
        merge([0, 0, 0], [0, 0, 0], [0, 0, 0], R, M, [0, 0, 0], [0, 0, 0], [0, 0, 0], R, M)


def test_unknown_friction_load():
    with pytest.raises(ValueError, match="friction_load"):
        collide_pair(**PAIR, friction_load="gross")
