import jax
import jax.numpy as jnp
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr.receptance import euler_tail


@pytest.fixture
def track():
    return jc.load_preset("afferrante2009").track


def test_point_receptance_eq30(track):
    w = 2 * np.pi * np.array([450.0, 1000.0, 3000.0])
    h = np.asarray(jc.receptance(track, w))
    ref = np.exp(-0.75j * np.pi) / (2 * np.sqrt(2) * (56.0 ** 3 * 207e9 * 2.35e-5) ** 0.25 * w ** 1.5)
    np.testing.assert_allclose(h, ref, rtol=1e-14)
    assert np.all(h.imag < 0)            # dissipative (radiating) under exp(+i omega t)


def test_green_function_solves_the_beam_equation(track):
    """EJ w'''' = m omega^2 w away from the force, zero slope and shear jump 1 N at the force."""
    w = 2 * np.pi * 800.0
    ej, m = 207e9 * 2.35e-5, 56.0
    h = lambda x: euler_tail(track, w, x)
    d = lambda f: jax.grad(lambda x: jnp.real(f(x))), jax.grad(lambda x: jnp.imag(f(x)))

    def deriv(f, n):
        for _ in range(n):
            f = (lambda g: lambda x: jax.jvp(g, (x,), (jnp.ones_like(x),))[1])(f)
        return f
    for x in (0.05, 0.3, 1.1):
        lhs = ej * deriv(h, 4)(x)
        assert abs(complex(lhs) - m * w ** 2 * complex(h(x))) <= 1e-9 * abs(m * w ** 2 * complex(h(x)))
    x0 = 1e-9
    assert abs(complex(deriv(h, 1)(x0))) <= 1e-6 * abs(complex(h(0.0)))
    assert complex(2 * ej * deriv(h, 3)(x0)) == pytest.approx(1.0, rel=1e-5)
    assert complex(h(jnp.asarray(0.2))) == pytest.approx(complex(h(jnp.asarray(-0.2))))


def test_rigid_wheel(track):
    wheel = jc.load_preset("afferrante2009").wheel
    w = np.array([100.0, 5000.0])
    np.testing.assert_allclose(np.asarray(jc.wheel_receptance(wheel, w)), -1 / (350.0 * w ** 2))


def test_unknown_track_type():
    with pytest.raises(TypeError, match="no receptance model"):
        jc.receptance(object(), 1.0)
