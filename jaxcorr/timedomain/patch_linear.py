"""The FASTSIM laws of the time-domain model linearised about the steady state, by automatic
differentiation of the discrete laws on the plan's grid: the small-amplitude reference of the validation
([`validate.validation_table`][jaxcorr.timedomain.validate.validation_table]) that shares the simulator's
discretisation of the contact and none of its time integration.

`fastsim`: Q_P = dFx/dP and Q_Omega = -(R/V) dFx/dxi of steady FASTSIM
([`patch.steady`][jaxcorr.timedomain.patch.steady]) at (P0, xi0), W_P and W_Omega the same of its frictional
power, all real. `transient_fastsim`: the march ([`patch.march`][jaxcorr.timedomain.patch.march]) S_k =
F(S_{k-1}, u_k) with u = (P, xi) linearised, dS_k = A dS_{k-1} + B du_k; with du_k = U exp(i omega t_k) the
periodic response is S = (I - exp(-i omega dt) A)^-1 B U, and Fx_k = Fx(S_{k-1}, u_k) gives complex
coefficients of omega; W is there the friction work that a rail point has received when it leaves the grid
(times V per unit length: V sum_j strip_work_j dy), referred to the ripple's phase at that point, exp(i k X)
with X = x + grid.x[-1], as `model.creep = "transient_fastsim"` defines it. Both enter the wheel-inertia
coupling of Afferrante & Ciavarella (2009), eqs 25–28, as
[`jaxcorr.coupling.transfer`][jaxcorr.coupling.transfer] does.
"""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

import jax
import jax.numpy as jnp
import numpy as np
from jax.flatten_util import ravel_pytree

from .. import contact as fd_contact
from ..coupling import Response, inertia_factor, normal_load_amplitude
from ..params import Ripple
from . import patch, wheels


class Linear(NamedTuple):
    """Coefficients (complex, (n,)): q_p (-), q_omega (N s/rad), w_p (m/s), w_omega (W s/rad); xi0:
    the mean creepage (-)."""

    q_p: np.ndarray
    q_omega: np.ndarray
    w_p: np.ndarray
    w_omega: np.ndarray
    xi0: float


def coefficients(system, plan, omega) -> Linear:
    """Linearised FASTSIM law of `plan` (`fastsim` or `transient_fastsim`) at the angular
    frequencies omega (rad/s, (n,)); concrete NumPy."""
    if plan.patch is None:
        raise ValueError(f"creep_law = {plan.creep_law!r}: the plan has no FASTSIM grid")
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    c, grid, v = patch.patch_constants(system), plan.patch.grid(), plan.speed
    radius = float(system.wheel.radius)
    xi0 = jax.jit(lambda cc, t: patch.mean_creepage(cc, grid, t))(c, wheels.mean_tangential_force(system))
    u0 = jnp.stack([jnp.asarray(c.load0, dtype=xi0.dtype), xi0])
    if plan.creep_law == "fastsim":

        def out(u):
            f = patch.steady(c, grid, u[0], u[1], v)
            return jnp.stack([f.fx, f.power])

        jac = np.asarray(jax.jit(jax.jacfwd(out))(u0))  # rows fx, power; columns P, xi
        ones = np.ones_like(omega) + 0j
        d_fx, d_w = jac[0][None, :] * ones[:, None], jac[1][None, :] * ones[:, None]
    else:
        steady = jax.jit(lambda cc, xi: patch.steady_map(cc, grid, cc.load0, xi, v)[1])(c, xi0)
        s0, unravel = ravel_pytree(steady)

        def step(s_flat, u):
            f, new = patch.march(c, grid, unravel(s_flat), u[0], u[1], v)
            return ravel_pytree(new)[0], jnp.stack([f.fx, jnp.sum(f.strip_work) * grid.dy * v])

        # both Jacobians of the step in one compiled program: state (A, B) and outputs (O_s, O_u)
        jac = jax.jit(jax.jacfwd(step, argnums=(0, 1)))(s0, u0)
        (a_mat, b_mat), (o_s, o_u) = ((np.asarray(m) for m in row) for row in jac)
        d_fx = np.empty((omega.size, 2), complex)
        d_w = np.empty((omega.size, 2), complex)
        for k, w in enumerate(omega):
            lag = np.exp(-1j * w * plan.dt)
            resp = np.linalg.solve(np.eye(s0.size) - lag * a_mat, b_mat)  # dS_k per du_k, (n_s, 2)
            # the outputs of step k depend on S_{k-1} = lag S_k and on u_k
            d_fx[k], d_w[k] = lag * (o_s @ resp) + o_u
            d_w[k] *= np.exp(-1j * w / v * plan.strip_offset)  # landed at X = x + strip_offset
    to_omega = -radius / v
    return Linear(
        q_p=d_fx[:, 0],
        q_omega=d_fx[:, 1] * to_omega,
        w_p=d_w[:, 0],
        w_omega=d_w[:, 1] * to_omega,
        xi0=float(xi0),
    )


def response(system, plan, wavelength, amplitude) -> Response:
    """First-order response to the ripple `amplitude` exp(i k x) (m) at the wavelengths (m) with the
    linearised FASTSIM law of `plan` ([`coefficients`][jaxcorr.timedomain.patch_linear.coefficients]) in place
    of eqs 16–19, the steady track and wheel receptances and the Hertz stiffness of
    [`jaxcorr.coupling.response`][jaxcorr.coupling.response], no lag."""
    lam = np.atleast_1d(np.asarray(wavelength, dtype=float))
    omega = 2 * np.pi * plan.speed / lam
    lin = coefficients(system, plan, omega)
    k_hertz = fd_contact.geometry(system).k_hertz
    rippled = dataclasses.replace(system, ripple=Ripple(amplitude=amplitude))
    p1 = np.asarray(normal_load_amplitude(rippled, jnp.asarray(omega), k_hertz))
    g = np.asarray(
        inertia_factor(system, jnp.asarray(omega), jnp.asarray(lin.q_omega), -jnp.real(lin.q_omega))
    )
    omega1 = lin.q_p * g * p1
    return Response(
        p1=p1,
        q1=lin.q_p * (1 + lin.q_omega * g) * p1,
        omega1=omega1,
        w1=(lin.w_p + lin.w_omega * lin.q_p * g) * p1,
        omega=omega,
        zeta=fd_contact.dimensionless_frequency(float(fd_contact.geometry(system).a0), lam),
    )
