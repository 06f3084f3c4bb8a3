"""The rail's 2 x 2 receptance at the running surface: vertical and longitudinal motion under vertical
and longitudinal surface forces (m/N, exp(+i omega t)).

With the section coordinates q = (w, ψ, u) (deflection, positive downward; rotation, ψ = ∂w/∂x for an
Euler beam; axial displacement, positive toward +x) the running surface at height h above the neutral
axis moves by w_s = w and u_s = u + h ψ (the sign: [`rail_section`][jaxcorr.receptances.rail_section];
the head of a sagging rail moves toward the load). A longitudinal surface force Q does virtual work
Q δu_s, so it loads the rail with an axial force Q and a moment Q h. With J = [[1, 0, 0], [0, h, 1]]
the surface receptance is H = J G Jᵀ, G the receptances among (w, ψ, u), which are uncoupled between the
bending (w, ψ) and the axial bar u (the pads' longitudinal springs are taken at the neutral axis: their
lever arm to the foot is not modelled):

    H_vv = G_wF,  H_vl = h G_wM,  H_lv = h G_ψF,  H_ll = G_uQ + h^2 G_ψM,

so that reciprocity H_lv(x1, x2) = H_vl(x2, x1) holds by construction. For an Euler rail on a smeared
support, G_ψF = ∂G/∂x1, G_wM = ∂G/∂x2 and G_ψM = ∂²G/∂x1∂x2 of today's receptance G(x1 - x2).
"""

import jax
import jax.numpy as jnp
import numpy as np

from .._checks import check_finite, check_positive, track_model
from ..params import ContinuousTrack, DiscreteTrack, EulerTail, MeasuredTrack
from .measured_data import measured
from .rail_continuous import continuous, euler_tail, foundation_stiffness
from .rail_discrete_section import (
    axial_cross,
    axial_point,
    axial_support_stiffness,
    bending_cross,
    bending_point,
)
from .rail_section import ODD, axial_wave, greens, section_waves


def _assemble(rail, w_f, psi_f, w_m, psi_m, axial):
    """[[H_vv, H_vl], [H_lv, H_ll]] on the last two axes from the section receptances."""
    h = rail.head_height
    hvv, hvl, hlv, hll = jnp.broadcast_arrays(w_f, h * w_m, h * psi_f, axial + h * h * psi_m)
    return jnp.stack([jnp.stack([hvv, hvl], -1), jnp.stack([hlv, hll], -1)], -2)


def _vertical_only(hvv):
    zero = jnp.zeros_like(hvv)
    return jnp.stack([jnp.stack([hvv, zero], -1), jnp.stack([zero, zero], -1)], -2)


def _continuous(track, omega, x1, x2, axial=True):
    y = x1 - x2
    ks, amps = section_waves(track.rail, track.beam, omega, foundation_stiffness(track, omega))
    kappa, amp = axial_wave(track.rail, omega, axial_support_stiffness(track, omega) / track.spacing)
    bend = {name: greens(ks, amps[name], ODD[name], y) for name in ("psiF", "wM", "psiM")}
    axial = amp * jnp.exp(-1j * kappa * jnp.abs(y)) if axial else 0.0
    return _assemble(track.rail, continuous(track, omega, y), bend["psiF"], bend["wM"], bend["psiM"], axial)


def _discrete(track, omega, x1, x2, axial=True):
    bend = bending_cross(track, omega, x1, x2)
    bar = axial_cross(track, omega, x1, x2) if axial else 0.0
    return _assemble(track.rail, bend["wF"], bend["psiF"], bend["wM"], bend["psiM"], bar)


def _euler_tail(track, omega, x1, x2, axial=True):
    return _vertical_only(euler_tail(track, omega, x1 - x2))


def _measured(track, omega, x1, x2, axial=True):
    return _vertical_only(measured(track, omega, 0.0) + 0 * (x1 - x2))


_SURFACE = {
    EulerTail: _euler_tail,
    ContinuousTrack: _continuous,
    DiscreteTrack: _discrete,
    MeasuredTrack: _measured,
}


def surface_receptance(track, omega, x_response, x_force):
    """Receptance (m/N, complex) at the running surface of `track`: shape broadcast(omega, x_response,
    x_force) + (2, 2), rows the response and columns the force, each ordered (vertical, longitudinal):
    [[H_vv, H_vl], [H_lv, H_ll]]. Vertical is positive downward, longitudinal positive toward +x.

    omega: angular frequency (rad/s, > 0); x_response, x_force: positions along the rail (m, finite). On a
    [`DiscreteTrack`][jaxcorr.params.DiscreteTrack] they are measured from a support (supports at multiples
    of `track.spacing`); the other tracks depend on x_response - x_force only. H_vv is
    [`receptance`][jaxcorr.receptances.receptance] (or
    [`cross_receptance`][jaxcorr.receptances.rail_discrete.cross_receptance]) of the same track. The
    lever arm is `rail.head_height`, the longitudinal support `track.pad_longitudinal_stiffness`,
    `track.pad_longitudinal_damping` and `track.pad_longitudinal_loss_factor`. An
    [`EulerTail`][jaxcorr.params.EulerTail] (Afferrante & Ciavarella 2009) has no cross-section and a
    [`MeasuredTrack`][jaxcorr.params.MeasuredTrack] only the vertical point receptance (x_response =
    x_force): both give [[H_vv, 0], [0, 0]]. Derivation: the module docstrings of [`surface`][jaxcorr.receptances.surface] and
    [`rail_section`][jaxcorr.receptances.rail_section].

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    track = jc.load_preset("x2_uic60").track
    omega = 2 * np.pi * np.array([200.0, 1000.0])  # rad/s
    H = jc.surface_receptance(track, omega, 0.0, 0.0)  # above a sleeper, shape (2, 2, 2)
    print(abs(H[:, 1, 1]))  # |longitudinal point receptance| (m/N)
    ```
    """
    track_model(_SURFACE, track, "surface receptance")  # refuses an unknown track type
    check_positive("omega", omega, "rad/s")
    check_finite("x_response", x_response, "m")
    check_finite("x_force", x_force, "m")
    if isinstance(track, MeasuredTrack):
        _check_point(x_response, x_force)
    return _surface(track, omega, x_response, x_force)


def surface_matrix(track, omega, x_response, x_force, axial=True):
    """[`surface_receptance`][jaxcorr.receptances.surface.surface_receptance] without the argument checks,
    for use inside compiled programs (the coupled solve): shape broadcast(omega, x_response, x_force) +
    (2, 2) (m/N). A measured track gives its point receptance whatever the positions. axial: False holds
    the rail's axial motion at zero (H_ll = h^2 G_ψM; `model.rail_longitudinal = "rotation"`)."""
    omega, x1, x2 = (jnp.asarray(v, dtype=float) for v in (omega, x_response, x_force))
    return _SURFACE[type(track)](track, omega, x1, x2, axial)


def surface_point(track, omega):
    """The point surface receptance (..., 2, 2) (m/N) at the wheel: at `track.position` on a
    [`DiscreteTrack`][jaxcorr.params.DiscreteTrack] (as [`receptance`][jaxcorr.receptances.receptance] there),
    at any point of the other tracks."""
    return point_matrix(surface_point_parts(track, omega))  # with the axial bar (`surface`)


def surface_point_parts(track, omega, axial=True):
    """(H_vv, H_vl, H_ll) of [`surface_point`][jaxcorr.receptances.surface.surface_point], each of omega's
    shape (m/N): at one point reciprocity gives H_lv = H_vl (G_wM(x, x) = G_ψF(x, x)), so three lattice
    sums instead of four on the discrete track. Kept apart (not stacked into a matrix) for the map's
    table: XLA fused the stacking with its producers and computed them again for each entry. axial: False
    holds the rail's axial motion at zero (`model.rail_longitudinal = "rotation"`)."""
    if not isinstance(track, DiscreteTrack):
        h = surface_matrix(track, omega, 0.0, 0.0, axial)
        return h[..., 0, 0], h[..., 0, 1], h[..., 1, 1]
    omega = jnp.asarray(omega, dtype=float)
    bend = bending_point(track, omega, track.position)
    h = track.rail.head_height
    bar = axial_point(track, omega, track.position) if axial else 0.0
    hvv, hvl, hll = jnp.broadcast_arrays(bend["wF"], h * bend["psiF"], bar + h * h * bend["psiM"])
    return hvv, hvl, hll


def point_matrix(parts):
    """The symmetric 2 x 2 point receptance (..., 2, 2) from (H_vv, H_vl, H_ll) (m/N)."""
    hvv, hvl, hll = parts
    return jnp.stack([jnp.stack([hvv, hvl], -1), jnp.stack([hvl, hll], -1)], -2)


def _check_point(x_response, x_force):
    if isinstance(x_response, jax.core.Tracer) or isinstance(x_force, jax.core.Tracer):
        return
    gap = np.asarray(x_response, dtype=float) - np.asarray(x_force, dtype=float)
    if np.any(gap != 0):
        raise ValueError(
            f"x_response - x_force = {gap.ravel()[gap.ravel() != 0][0]:g} (m): a measured track has only "
            "its point receptance, x_response must equal x_force"
        )


@jax.jit
def _surface(track, omega, x_response, x_force):
    return surface_matrix(track, omega, x_response, x_force)
