"""Wheel of the time-domain model: vertical motion of the unsprung mass, optionally on a primary
suspension to a sprung mass, and rotation with inertia I_w under a constant torque.

Sign conventions are those of the frequency-domain model (Afferrante & Ciavarella 2009, eqs 24–28): displacements positive
downward; creepage eps = 1 - Omega R / V; the creep force Q accelerates the wheel's rotation,
I_w dOmega/dt = (Q - Q0) R, so the constant torque Q0 R with Q0 = tau mu P0 holds the mean tractive ratio
at tau (for eps > 0 it is a braking torque; the model is symmetric in the sign of eps).
The static load P0 is applied to the sprung mass when there is a suspension, else to the wheel.
"""

import jax.numpy as jnp

from .. import friction


def mean_tangential_force(system, speed=None):
    """Q0 = tau mu P0 (N): the torque Q0 R sets the mean tractive ratio. With a falling friction law
    (`model.friction_law`) and the speed V (m/s), Q0 = tau mu phi(V eps0) P0
    ([`jaxcorr.friction.mean_force`][jaxcorr.friction.mean_force]), which keeps the mean creepage at eps0."""
    if speed is not None and system.model.friction_law != "constant":
        return friction.mean_force(system, speed)
    c = system.contact
    return c.tractive_ratio * c.friction * c.normal_load


def vertical_accelerations(wheel, suspension, static_load, contact_force, zw, zwd, zb, zbd):
    """(d^2 z_w/dt^2, d^2 z_b/dt^2) in m/s^2 of the wheel and the sprung mass (shape (1,), or zb itself,
    zero-size, without a suspension). static_load: P0 (N); contact_force: P (N, upward on the wheel).
    Several wheels: zw, zwd, zb, zbd and the force of shape (n_wheels,), each wheel on its own spring."""
    if not suspension:
        return (static_load - contact_force) / wheel.mass, zb
    spring = wheel.suspension_stiffness * (zb - zw) + wheel.suspension_damping * (zbd - zwd)
    return (
        jnp.reshape((spring - contact_force) / wheel.mass, jnp.shape(zw)),
        (static_load - spring) / wheel.sprung_mass,
    )


def angular_acceleration(system, tangential_force, speed=None):
    """dOmega/dt = (Q - Q0) R / I_w (rad/s^2); zero for I_w = inf (constant creepage). speed: V (m/s) for the
    mean force of a falling friction law
    ([`mean_tangential_force`][jaxcorr.timedomain.wheels.mean_tangential_force])."""
    inertia = jnp.asarray(system.wheel.inertia)
    infinite = jnp.isinf(inertia)
    safe = jnp.where(infinite, 1.0, inertia)
    acc = (tangential_force - mean_tangential_force(system, speed)) * system.wheel.radius / safe
    return jnp.where(infinite, 0.0, acc)


def torsion_accelerations(system, drive, tangential_force, speed, om, twist, om_drive):
    """(dOmega/dt, dphi/dt, dOmega_d/dt) of a wheel on an elastic axle to a drive (rad/s^2, rad/s,
    rad/s^2), the model of [`jaxcorr.stability`][jaxcorr.stability]: I_w dOmega/dt = Q R - k_t phi - c_t
    (Omega - Omega_d), dphi/dt = Omega - Omega_d, and (drive, a finite `wheel.drive_inertia`) the drive's
    share I_d/2 per wheel, which carries the mean torque: (I_d/2) dOmega_d/dt = k_t phi + c_t (Omega -
    Omega_d) - Q0 R. A speed-controlled drive (I_d = inf) keeps Omega_d constant. One simulated wheel on one
    rail stands for both wheels of the wheelset moving together (the symmetric motions)."""
    w = system.wheel
    shaft = w.axle_torsional_stiffness * twist + w.axle_torsional_damping * (om - om_drive)
    acc = (tangential_force * w.radius - shaft) / w.inertia
    if not drive:
        return acc, om - om_drive, jnp.zeros_like(om_drive)
    q0 = mean_tangential_force(system, speed)
    return acc, om - om_drive, (shaft - q0 * w.radius) / (0.5 * w.drive_inertia)
