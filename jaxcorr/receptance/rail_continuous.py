"""Receptances of a rail on continuous support.

So far: the high-frequency tail of the Euler–Bernoulli beam (Afferrante & Ciavarella 2009, eq 30).
"""

import jax.numpy as jnp


def euler_tail(track, omega, x=0.0):
    """Point receptance of an unsupported infinite Euler beam, H = e^{-i 3pi/4} / (2 sqrt2 (m^3 E J)^{1/4}
    omega^{3/2}) at x = 0 (eq 30), and its transfer receptance at distance x (m/N, complex).

    The support plays no role above ~450 Hz, which is where the paper uses it. With the bending
    wavenumber k = (m omega^2 / EJ)^{1/4}, the outgoing (exp(+i omega t)) solution is
    H(x) = A (e^{-i k|x|} - i e^{-k|x|}) with A = H(0)/(1 - i) (zero slope under the force, shear jump
    equal to the force); H(0) = -(1 + i)/(4 EJ k^3) is eq 30.
    omega: angular frequency (rad/s, > 0), any shape; x: distance from the force (m).
    """
    rail = track.rail
    ej = rail.youngs_modulus * rail.second_moment
    m = rail.mass_per_length
    # omega * sqrt(omega), not omega ** 1.5: XLA's general pow is ~10x slower on a map
    h0 = jnp.exp(-0.75j * jnp.pi) / (2 * jnp.sqrt(2.0) * (m ** 3 * ej) ** 0.25 * (omega * jnp.sqrt(omega)))
    if isinstance(x, (int, float)) and x == 0:
        return h0
    k = (m * omega ** 2 / ej) ** 0.25
    ax = jnp.abs(x)
    return h0 * (jnp.exp(-1j * k * ax) - 1j * jnp.exp(-k * ax)) / (1 - 1j)
