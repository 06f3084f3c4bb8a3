"""The track's receptances between N wheel–rail contacts, as the coupled solve
([`jaxcorr.solve`][jaxcorr.solve]) takes them: vertical only (N x N), or vertical and longitudinal at
the running surface (2N x 2N, ordered per contact (vertical, longitudinal)), by `model.rail_longitudinal`.

The contacts stand at positions x_j = x_0 - s_j along the rail for wheels s_j (m) behind the leading one
(the vehicle runs toward +x, so that the longitudinal axis of the surface receptance is the direction
of travel, as the solve's tangential forces are): x_0 = `track.position` on a
[`DiscreteTrack`][jaxcorr.params.DiscreteTrack] (measured from a support), 0 on the other tracks, which
depend on x_j - x_l only.
"""

import jax.numpy as jnp

from .params import DiscreteTrack, MeasuredTrack
from .receptances import receptance
from .receptances.rail_discrete import cross_receptance
from .receptances.surface import surface_matrix, surface_point_parts
from .solve import interleave


def contact_positions(track, spacings):
    """x_j (m), shape (N,): the contacts of wheels `spacings` s_j (m, (N,)) behind the leading one."""
    s = jnp.asarray(spacings, dtype=float)
    return (track.position if isinstance(track, DiscreteTrack) else 0.0) - s


def vertical_matrix(track, omega, spacings):
    """H[..., j, l] = deflection at contact j per unit force at contact l (m/N), omega.shape + (N, N).
    A measured track has no transfer receptance: it is refused for more than one contact."""
    s = jnp.asarray(spacings, dtype=float)
    omega = jnp.asarray(omega)[..., None, None]
    if s.shape[0] == 1:
        return receptance(track, omega)
    if isinstance(track, MeasuredTrack):
        raise ValueError(
            "a measured track receptance has no cross-receptance between wheels: several "
            "wheels on one rail need a track model (euler_tail, continuous or discrete)"
        )
    if isinstance(track, DiscreteTrack):
        x = contact_positions(track, s)
        return cross_receptance(track, omega, x[:, None], x[None, :])
    distance = jnp.abs(s[:, None] - s[None, :])
    diagonal = jnp.eye(s.shape[0], dtype=bool)
    # the point receptance on the diagonal (x = 0 exactly), transfer receptances off it
    return jnp.where(diagonal, receptance(track, omega), receptance(track, omega, distance))


def surface_contact_matrix(track, omega, spacings, axial=True):
    """The (..., 2N, 2N) surface receptances between the contacts (m/N), per contact (vertical,
    longitudinal): [`surface_matrix`][jaxcorr.receptances.surface.surface_matrix] of every pair,
    interleaved ([`interleave`][jaxcorr.solve.interleave]); axial: False holds the rail's axial motion at
    zero (`model.rail_longitudinal = "rotation"`)."""
    x = contact_positions(track, spacings)
    omega = jnp.asarray(omega)[..., None, None]
    return interleave(surface_matrix(track, omega, x[:, None], x[None, :], axial))


def contact_matrix(system, omega, spacings):
    """The track matrix of the solve for `system`'s `model.rail_longitudinal`: `vertical_matrix` for
    `rigid`, `surface_contact_matrix` for `surface` and, without the axial bar, for `rotation`."""
    option = system.model.rail_longitudinal
    if option in ("surface", "rotation"):
        return surface_contact_matrix(system.track, omega, spacings, axial=option == "surface")
    return vertical_matrix(system.track, omega, spacings)


def contact_blocks(system, omega, spacings):
    """`contact_matrix`, or for one contact with `surface` or `rotation` its four blocks (H_vv, H_vl, H_lv, H_ll), each
    omega.shape + (1, 1) (m/N), from the point's own lattice sums
    ([`surface_point_parts`][jaxcorr.receptances.surface.surface_point_parts]): the solve takes either,
    and the blocks spare the map's exact points the general two-point sums and a stacked matrix."""
    option = system.model.rail_longitudinal
    if option in ("surface", "rotation") and jnp.shape(spacings)[0] == 1:
        omega = jnp.asarray(omega, dtype=float)
        hvv, hvl, hll = surface_point_parts(system.track, omega, axial=option == "surface")
        return tuple(v[..., None, None] for v in (hvv, hvl, hvl, hll))
    return contact_matrix(system, omega, spacings)


__all__ = [
    "contact_blocks",
    "contact_matrix",
    "contact_positions",
    "surface_contact_matrix",
    "vertical_matrix",
]
