import math

import pytest

from cohesive.physics.properties import Particle, Wall, effective_modulus, identical_pair, pair_properties
from cohesive.physics.validation import InputError


def test_identical_spheres_closed_forms():
    r, rho, E, nu = 0.005, 1000.0, 7e9, 0.25
    p = identical_pair(r, rho, E, nu)
    m = 4.0 / 3.0 * math.pi * rho * r**3
    assert p.R_eff == pytest.approx(r / 2, rel=1e-15)
    assert p.m_eff == pytest.approx(m / 2, rel=1e-15)
    assert p.E_eff == pytest.approx(E / (2 * (1 - nu**2)), rel=1e-15)


def test_wall_limit_equals_huge_partner():
    p1 = Particle(0.003, 2500.0, 70e9, 0.22)
    wall = Wall(200e9, 0.3)
    big = Particle(1e9, 1e9, 200e9, 0.3)
    pw, pb = pair_properties(p1, wall), pair_properties(p1, big)
    assert pw.R_eff == p1.radius and pw.m_eff == p1.mass
    assert pb.R_eff == pytest.approx(pw.R_eff, rel=1e-11)
    assert pb.m_eff == pytest.approx(pw.m_eff, rel=1e-11)
    assert pw.E_eff == pytest.approx(effective_modulus(70e9, 0.22, 200e9, 0.3), rel=1e-15)


@pytest.mark.parametrize(
    "kwargs, key",
    [
        (dict(radius=0.0, density=1.0, youngs_modulus=1.0, poisson_ratio=0.2), "radius"),
        (dict(radius=-1.0, density=1.0, youngs_modulus=1.0, poisson_ratio=0.2), "radius"),
        (dict(radius=1.0, density=0.0, youngs_modulus=1.0, poisson_ratio=0.2), "density"),
        (dict(radius=1.0, density=1.0, youngs_modulus=float("nan"), poisson_ratio=0.2), "youngs_modulus"),
        (dict(radius=1.0, density=1.0, youngs_modulus=1.0, poisson_ratio=0.5), "poisson_ratio"),
        (dict(radius=1.0, density=1.0, youngs_modulus=1.0, poisson_ratio=-0.1), "poisson_ratio"),
        (dict(radius=float("inf"), density=1.0, youngs_modulus=1.0, poisson_ratio=0.1), "radius"),
    ],
)
def test_bad_particle_inputs_name_the_parameter(kwargs, key):
    with pytest.raises(InputError, match=key):
        Particle(**kwargs)


def test_error_message_states_allowed_range():
    with pytest.raises(InputError, match=r"0 <= poisson_ratio < 0.5"):
        Particle(1.0, 1.0, 1.0, 0.7)
