"""Steady creepages of the two field cases, from [`jaxcorr.curving`][jaxcorr.curving] with the published
vehicle data.

Metro: "Rail corrugation characteristics of Cologne Egg fastener section in small radius curve" (Z. Wang,
Z. Lei, Y. Zhao, Y. Xu, Shock and Vibration 2020): a metro type A vehicle at 40 km/h in a 350 m curve,
Table 2 (masses, primary stiffnesses, 2.5 m bogie wheelbase), Sec 5.2 (flange contact at a wheelset
offset of 9-10 mm, contact angle near zero on the inner wheel, the outer wheel on the rail shoulder),
Sec 5.3 (840 mm wheels, LMA tread, CN60 rail). X2: A. Johansson and J. C. O. Nielsen (2007), "Rail
corrugation growth - influence of powered wheelsets with wheel tread irregularities", Wear 262: tangent
track, UIC60 rail inclined 1:30, S1002 wheel (Sec 3.2), wheel circumference 3.46 m (Sec 5.2.1).

Every value the papers do not give is marked "assumption (ours)" here and in docs/curving.md, with the
reason. Shapes and conventions of the results: [`jaxcorr.curving.Creepages`][jaxcorr.curving.Creepages].
"""

from __future__ import annotations

import math

import jax
import jax.numpy as jnp

from .curving import GRAVITY, BogieData, Creepages, bogie_creepages, creep_coefficients, wheelset_creepages
from .presets import load_preset

# Metro case (Cologne Egg paper)
METRO_RADIUS = 350.0  # m, Sec 2 and 5.1
METRO_SPEED = 40.0 / 3.6  # m/s, Sec 2 and 5.1
CANT_BASE = 1.5  # m, distance of the rail centres of standard gauge
# assumption (ours): the paper gives no cant; we take the cant that balances 40 km/h in 350 m
METRO_CANT = CANT_BASE * math.sin(math.atan(METRO_SPEED**2 / (GRAVITY * METRO_RADIUS)))  # 0.0539 m
PRIMARY_SPRING_SPACING = 1.0  # m, assumption (ours): half the lateral distance of the axle-box springs
PRIMARY_LONGITUDINAL_STIFFNESS = 547000.0  # N/m, Table 2, taken per axle box (assumption: per box)
PRIMARY_LATERAL_STIFFNESS = 547000.0  # N/m, Table 2 (transverse), taken per axle box


def metro_bogie(rigid: bool = False) -> BogieData:
    """The leading bogie of the metro type A vehicle of the Cologne Egg paper.

    rigid: False uses the primary suspension of Table 2 (yaw stiffness 2 k_x b^2 per wheelset with the
    axle-box longitudinal stiffness k_x and the spring half-spacing b = 1.0 m, ours; lateral 2 k_y);
    True makes the wheelsets rigid in the frame (the bogie that cannot steer, psi_1 = a/R + frame yaw).
    The creep coefficients are Kalker's for the Hertz contact of the `metro_cologne_egg` preset.
    """
    system = load_preset("metro_cologne_egg")
    f11, f22 = creep_coefficients(system)
    k_psi = 2 * PRIMARY_LONGITUDINAL_STIFFNESS * PRIMARY_SPRING_SPACING**2
    k_y = 2 * PRIMARY_LATERAL_STIFFNESS
    return BogieData(
        rolling_radius=0.42,  # m, Sec 5.3: 840 mm wheel
        half_gauge=0.75,  # m, assumption (ours): contact points 1.5 m apart on standard gauge
        conicity=0.10,  # assumption (ours): a new LMA tread on 1:40 inclined CN60 rails
        flange_clearance=0.010,  # m, Sec 5.2: the flange touches at a wheelset offset of 9-10 mm
        half_wheelbase=1.25,  # m, Table 2: bogie wheelbase 2.5 m
        yaw_stiffness=math.inf if rigid else k_psi,
        lateral_stiffness=math.inf if rigid else k_y,
        f11=f11,
        f22=f22,
        wheelset_mass=1420.0,  # kg, Table 2
        frame_mass=4420.0 + 26040.0 / 2,  # kg, Table 2: frame and half the car body
        tread_contact_angle=0.025,  # rad, assumption (ours): the 1:40 tread, "near zero" (Sec 5.2)
        flange_contact_angle=0.35,  # rad, assumption (ours): contact on the rail shoulder (Sec 5.2)
    )


def metro_creepages(rigid: bool = False) -> Creepages:
    """Creepages of the four wheels of the leading metro bogie at 40 km/h in the 350 m curve, with the
    balancing cant (our assumption); see [`metro_bogie`][jaxcorr.curving_cases.metro_bogie]. Shape (2, 2):
    [lead/trail, inner/outer]."""
    return bogie_creepages(metro_bogie(rigid), METRO_RADIUS, METRO_SPEED, METRO_CANT, CANT_BASE)


# X2 case (Johansson & Nielsen 2007)
X2_ROLLING_RADIUS = 3.46 / (2 * math.pi)  # m, Sec 5.2.1: one wheel circumference is 3.46 m
# assumption (ours): the contact angle of a centred new S1002 wheel on UIC60 inclined 1:30 (Sec 3.2);
# the paper gives no contact angle, we take the rail inclination
X2_CONTACT_ANGLE = math.atan(1 / 30)


def x2_creepages() -> tuple[jax.Array, jax.Array, jax.Array, jax.Array]:
    """Steady creepages of a centred X2 wheelset on the paper's tangent track (R = inf, y = psi = 0):
    (xi, eta, phi, r) of [`jaxcorr.curving.wheelset_creepages`][jaxcorr.curving.wheelset_creepages], each of
    shape (2,) for (inner, outer) = (left, right). The curving parts vanish: xi = eta = 0; only the spin of
    the tread cone sin(gamma)/r remains. The tractive creepage is the model's mean creepage
    (`contact.tractive_ratio`), not part of this kinematics."""
    return wheelset_creepages(
        jnp.inf, 0.0, 0.0, X2_ROLLING_RADIUS, 0.75, 0.2, X2_CONTACT_ANGLE, X2_CONTACT_ANGLE
    )
