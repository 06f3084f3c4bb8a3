"""Track and wheel receptances: pure functions omega -> H (m/N, complex, exp(+i omega t) convention,
positive downward under a downward force). ``receptance(track, omega, x)`` dispatches on the track type."""

from ..params import ContinuousTrack, DiscreteTrack, EulerTail
from .rail_continuous import continuous, euler_on_foundation, euler_tail, timoshenko_on_foundation
from .rail_discrete import cross_receptance, discrete
from .support import support_stiffness
from .wheel import rigid_wheel

_TRACK_RECEPTANCES = {EulerTail: euler_tail, ContinuousTrack: continuous, DiscreteTrack: discrete}


def receptance(track, omega, x=0.0):
    """Rail receptance of ``track`` at angular frequency ``omega`` (rad/s), at distance ``x`` (m) from the
    force (x = 0: point receptance). Broadcasts over ``omega``."""
    try:
        fun = _TRACK_RECEPTANCES[type(track)]
    except KeyError:
        raise TypeError(f"no receptance model for track type {type(track).__name__}") from None
    return fun(track, omega, x)


def wheel_receptance(wheel, omega):
    """Vertical receptance of ``wheel`` at the contact (m/N)."""
    return rigid_wheel(wheel, omega)


__all__ = ["receptance", "wheel_receptance", "euler_tail", "euler_on_foundation",
           "timoshenko_on_foundation", "continuous", "discrete", "cross_receptance", "support_stiffness", "rigid_wheel"]
