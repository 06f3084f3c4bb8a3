"""The FASTSIM creep laws of the growth model (`model.creep = "fastsim"`): the zeroth-order
coefficients Q_P, Q_Omega, W_P, W_Omega of Afferrante & Ciavarella (2009, "Short-pitch rail
corrugation: a possible resonance-free regime as a step forward to explain the 'enigma'?", Wear, eq 6)
from steady FASTSIM (Kalker 1982, "A fast algorithm for the simplified theory of rolling contact",
Vehicle System Dynamics 11, 1–13) linearised by automatic differentiation, and the strip grid and strip
dissipations from which [`jaxcorr.lateral_wear`][jaxcorr.lateral_wear] distributes the first-order
dissipation (and so the Archard wear) across the contact. A creep law returns linearised coefficients
and imports nothing of the solve above it.

The steady contact at load N and wheel speed Omega: creepages (xi, eta, phi) with xi = 1 - Omega R / V
and eta, phi from `system.contact`; Hertz semi-axes a = a0 (N/P0)^(1/3), b = b0 (N/P0)^(1/3) with
a0, b0 of [`jaxcorr.contact.geometry`][jaxcorr.contact.geometry] (fixed curvatures); FASTSIM on an n x n grid
fitted to the patch (`model.creep_grid`), Kalker's three flexibilities, `model.creep_pressure`. Then

    Q(N, Omega) = Fx,    W(N, Omega) = V D,   D = xi Fx + eta Fy + phi Mz = sum_j D_j,

D_j = sum_i [(xi - phi y_j) px + (eta + phi x_i) py] dA the rigid-slip power (per unit speed) of
strip j. In steady rolling the material of a strip enters and leaves the patch without traction, so its
stored elastic energy is steady and D_j is the frictional work of the strip per unit rolled length: the
frictional power of the contact. FASTSIM's element friction work (`Fastsim.power`) converges to the
same value as the slip zone is resolved, but at the small tractive ratios of corrugation problems the
slip zone of the elliptic pressure is a fraction of an element (it grows like tau^2) and the element
work is then wrong by a large factor on any affordable grid (docs/contact.md, "Creep laws in the growth
model"), so the rigid-slip form is used. With Archard's law (wear depth k_w p |s| dx / H per element,
the friction work over mu, Johansson & Nielsen 2007, Wear 262, eq 4) the depth worn per passage on
strip j is k_w D_j / (mu H dy) and the worn volume per metre of rail k_w W / (mu H V): the wear and the
dissipation are exactly proportional for constant friction.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from .. import contact
from ..params import CREEP_OPTIONS
from .fastsim import patch_grid
from .kalker import creepage_flexibilities
from .operating import ContactState, Linearisation, linearise, mean_creepage


def check_creep(system) -> str:
    """`system.model.creep`, or a ValueError naming the valid options."""
    creep = system.model.creep
    if creep not in CREEP_OPTIONS:
        raise ValueError(f"model.creep = {creep!r} is not one of {', '.join(CREEP_OPTIONS)}")
    return creep


def contact_state(system) -> ContactState:
    """The FASTSIM contact of `system` at its load P0: semi-axes a0, b of
    [`jaxcorr.contact.geometry`][jaxcorr.contact.geometry], Kalker's flexibilities, creepages eta, phi from
    `system.contact`."""
    g = contact.geometry(system)
    c = system.contact
    l1, l2, l3 = creepage_flexibilities(g.a0, g.b, g.shear_modulus, system.rail.poisson_ratio)
    return ContactState(
        eta=c.lateral_creepage,
        phi=c.spin,
        normal_load=c.normal_load,
        a=g.a0,
        b=g.b,
        friction=c.friction,
        l1=l1,
        l2=l2,
        l3=l3,
    )


@jax.jit
def steady_creepage(system):
    """Mean longitudinal creepage xi0 (-) with FASTSIM Fx(xi0) = tau mu P0 (differentiable,
    [`jaxcorr.creep.operating.mean_creepage`][jaxcorr.creep.operating.mean_creepage]) on the system's FASTSIM
    grid."""
    m, c = system.model, system.contact
    n = m.creep_grid
    target = c.tractive_ratio * c.friction * c.normal_load
    return mean_creepage(target, contact_state(system), nx=n, ny=n, pressure_shape=m.creep_pressure)


@jax.jit
def linearisation(system) -> Linearisation:
    """[`jaxcorr.creep.operating.Linearisation`][jaxcorr.creep.operating.Linearisation] of the system's
    FASTSIM contact at tau mu P0. Jitted (the System is a pytree, its options static): eager growth calls
    reuse one compiled program per set of model options, and inside a traced computation it is inlined."""
    m, c = system.model, system.contact
    n = m.creep_grid
    target = c.tractive_ratio * c.friction * c.normal_load
    return linearise(target, contact_state(system), nx=n, ny=n, pressure_shape=m.creep_pressure)


def strip_grid(system):
    """The system's FASTSIM grid ([`jaxcorr.creep.fastsim.Grid`][jaxcorr.creep.fastsim.Grid]: strip centres y,
    width dy)."""
    g = contact.geometry(system)
    n = system.model.creep_grid
    return patch_grid(g.a0, g.b, n, n)


def zeroth_order(system, speed) -> contact.Coefficients:
    """Zeroth-order coefficients of steady FASTSIM at speed V (m/s): Q_P = dFx/dN,
    Q_Omega = -(R/V) dFx/dxi, W_P = V dD/dN, W_Omega = -R dD/dxi (D = sum_j D_j; xi = 1 - Omega R/V)."""
    lin = linearisation(system)
    radius = system.wheel.radius
    return contact.Coefficients(
        q_p=lin.fx_n + 0 * speed,
        q_omega=-radius / speed * lin.fx_xi,
        w_p=speed * jnp.sum(lin.strips_n),
        w_omega=-radius * jnp.sum(lin.strips_xi) + 0 * speed,
    )
