"""Vertical receptances of the wheel at the contact point."""


def rigid_wheel(wheel, omega):
    """Rigid mass, H_w = -1/(M_w omega^2) (eq 30) (m/N). omega: angular frequency (rad/s, > 0)."""
    return -1.0 / (wheel.mass * omega ** 2) + 0j
