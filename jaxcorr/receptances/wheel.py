"""Vertical receptances of the wheel at the contact point (m/N, exp(+i omega t))."""

import jax
import jax.numpy as jnp

from .._checks import check_positive
from .._numerics import reciprocal


def rigid_wheel(wheel, omega):
    """Rigid mass, H_w = -1/(M_w omega^2) (eq 30) (m/N). omega: angular frequency (rad/s, > 0)."""
    return -1.0 / (wheel.mass * omega**2) + 0j


def suspension_stiffness(wheel, omega):
    """Dynamic stiffness the primary suspension adds at the wheel: `k*` in series with the sprung mass,
    K = `k*` (-M_b w^2) / (`k*` - M_b w^2) (N/m, complex), `k*` = k1 + i w c1; zero without suspension or
    sprung mass. omega: angular frequency w (rad/s), any shape. The division is the reciprocal of the
    denominator scaled to O(1) by |Re| + |Im| (a complex division at every frequency of a map costs ~3x
    more); where the denominator is 0 (neither a suspension nor a sprung mass) K is 0, with finite
    gradients (the input is masked, as in `jaxcorr._numerics.safe_div`)."""
    k = wheel.suspension_stiffness + 1j * omega * wheel.suspension_damping
    mb = wheel.sprung_mass * omega**2
    den = k - mb
    scale = jnp.abs(jnp.real(den)) + jnp.abs(jnp.imag(den))
    nonzero = scale > 0
    inv_scale = 1 / jnp.where(nonzero, scale, 1.0)
    unit = jnp.where(nonzero, den, 1.0) * inv_scale
    return jnp.where(nonzero, (-k * mb * inv_scale) * reciprocal(unit), 0j)


def modal_receptance(wheel, omega):
    """Sum of flexible wheel modes at the contact, sum_n 1/(m_n (w_n^2 - w^2 + 2 i z_n w_n w)) (m/N)."""
    f = jnp.asarray(wheel.modal_frequencies_hz, dtype=jnp.result_type(float))
    if f.size == 0:
        return 0j
    wn = 2 * jnp.pi * f
    zeta = jnp.asarray(wheel.modal_damping, dtype=wn.dtype)
    mass = jnp.asarray(wheel.modal_masses, dtype=wn.dtype)
    w = jnp.asarray(omega)[..., None]
    return jnp.sum(1 / (mass * (wn**2 - w**2 + 2j * zeta * wn * w)), axis=-1)


def wheel_receptance(wheel, omega):
    """Vertical receptance of the wheel (m/N, complex) at angular frequency `omega` (rad/s): rigid mass on
    its primary suspension, plus its flexible modes. Without suspension and modes it is exactly the rigid
    mass of eq 30.

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    print(jc.wheel_receptance(system.wheel, 2 * np.pi * 500.0))  # m/N, about -1 / (M w^2)
    ```
    """
    check_positive("omega", omega, "rad/s")
    return _wheel_receptance(wheel, omega)


@jax.jit
def _wheel_receptance(wheel, omega):
    # 1/(-M w^2 + K) as -(1/(M w^2)) / (1 - K/(M w^2)): a real division and the reciprocal of an O(1)
    # number (exactly -1/(M w^2) without suspension) instead of a complex division
    inv_mass = 1 / (wheel.mass * omega**2)
    rigid = -inv_mass * reciprocal(1 - suspension_stiffness(wheel, omega) * inv_mass)
    return rigid + modal_receptance(wheel, omega)
