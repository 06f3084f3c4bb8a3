"""Free and smeared-support Green's functions of the rail's section coordinates: deflection w (positive
downward), rotation ψ of the cross-section and axial displacement u, under a vertical force F (downward), a
moment M (the load conjugate to ψ: virtual work M δψ) and an axial force Q (exp(+i omega t), m/N, rad/N,
m/(N m), rad/(N m)).

Sign convention. x runs along the rail, u is positive toward +x, w downward, and ψ = ∂w/∂x for an
Euler–Bernoulli beam. A fibre at height z above the neutral axis moves along the rail by
u(z) = u + z ψ (plane sections normal to the axis: with the upward deflection -w, the rotation of the
section is -∂(-w)/∂x); under a downward load at x = 0 the rail sags, ψ < 0 for x > 0, and the head fibres
move toward the load (they are in compression). The running surface, at z = h, moves by u + h ψ.

Timoshenko beam (ψ independent of ∂w/∂x) on a foundation k_f per metre, loaded at x = 0:

    κGA (w'' - ψ') - k_f w + m ω^2 w = -F δ(x),   EJ ψ'' + κGA (w' - ψ) + ρJ ω^2 ψ = -M δ(x)

(from the virtual work of F δw + M δψ). With w(x) = (1/2π) ∫ ŵ(k) e^{ikx} dk the transformed system is

    [κGA k^2 + q,   ik κGA        ] [ŵ]   [F]
    [-ik κGA,       EJ k^2 + κGA - ρJ ω^2] [ψ̂] = [M],   q = k_f - m ω^2,

with determinant D(k) = a s^2 + b s + c, s = k^2 (as in
[`timoshenko_waves`][jaxcorr.receptances.rail_continuous.timoshenko_waves]) and inverse
(1/D) [[EJ k^2 + κGA - ρJω^2, -ik κGA], [ik κGA, κGA k^2 + q]]. Closing the contour in the upper half plane
for x > 0 (poles at -k_j, Im k_j <= 0) and in the lower one for x < 0, an even numerator N gives
-i Σ_j N(k_j) e^{-ik_j|x|} / D'(k_j) and an odd one sign(x) i Σ_j N(k_j) e^{-ik_j|x|} / D'(k_j), with
D'(k_j) = 2 k_j a (s_j - s_other) = 1 / P_j. Hence

    G_wF = -i Σ (EJ s_j + κGA - ρJω^2) P_j e,   G_ψF = -sign(x) Σ κGA k_j P_j e,
    G_wM = +sign(x) Σ κGA k_j P_j e,             G_ψM = -i Σ (κGA s_j + q) P_j e,

e = e^{-ik_j|x|}. Reciprocity is built in: G_wM(x) = G_ψF(-x). Euler–Bernoulli beam: from
G_wF = Σ a_j e (see [`euler_waves`][jaxcorr.receptances.rail_continuous.euler_waves]), ψ = ∂w/∂x and a
moment is conjugate to ∂w/∂x at the load, so G_ψF = ∂G/∂x = sign(x) Σ (-i k_j a_j) e,
G_wM = -∂G/∂x = sign(x) Σ (i k_j a_j) e and G_ψM = -∂²G/∂x² = Σ k_j^2 a_j e (continuous at x = 0: the
shear jump is in the third derivative). An odd Green's function vanishes at x = 0 (Σ_j of its amplitudes
is 0).

Axial bar on a longitudinal foundation k_x per metre: EA u'' + (m ω^2 - k_x) u = -Q δ(x),
u = Q e^{-iκ|x|} / (2iκ EA), κ^2 = (m ω^2 - k_x)/EA, Im κ <= 0; static limit
Q e^{-sqrt(k_x/EA)|x|} / (2 sqrt(k_x EA)). EA carries the rail loss factor as EJ does.
"""

import jax.numpy as jnp

from .rail_continuous import _outgoing, euler_waves, timoshenko_terms

GREENS = ("wF", "psiF", "wM", "psiM")
"""The bending Green's functions: response (w or ψ) to the load (F or M)."""
ODD = {"wF": False, "psiF": True, "wM": True, "psiM": False}
"""Which Green's functions are odd in x (they change sign across the load and vanish on it)."""


def section_waves(rail, beam, omega, kf=0.0):
    """(k1, k2) and {name: (a1, a2)} of the four bending Green's functions of `GREENS`:
    G(x) = σ(x) Σ_j a_j exp(-i k_j |x|), σ = sign(x) for the odd ones, 1 otherwise. `beam`: "euler" or
    "timoshenko"; `kf`: foundation stiffness per metre (N/m^2, 0 = free rail); omega (rad/s)."""
    if beam == "euler":
        ks, amps = euler_waves(rail, omega, kf)
        return ks, {
            "wF": amps,
            "psiF": tuple(-1j * k * a for k, a in zip(ks, amps, strict=True)),
            "wM": tuple(1j * k * a for k, a in zip(ks, amps, strict=True)),
            "psiM": tuple(k * k * a for k, a in zip(ks, amps, strict=True)),
        }
    if beam == "timoshenko":
        t = timoshenko_terms(rail, omega, kf)
        ks = tuple(k for k, _, _ in t["roots"])
        weights = tuple(1 / (2 * k * t["a"] * (s - other)) for k, s, other in t["roots"])
        return ks, {
            "wF": tuple(
                -1j * (t["ej"] * s + t["kga"] - t["rho_j_w2"]) * p
                for (_, s, _), p in zip(t["roots"], weights, strict=True)
            ),
            "psiF": tuple(-t["kga"] * k * p for k, p in zip(ks, weights, strict=True)),
            "wM": tuple(t["kga"] * k * p for k, p in zip(ks, weights, strict=True)),
            "psiM": tuple(
                -1j * (t["kga"] * s + t["q"]) * p for (_, s, _), p in zip(t["roots"], weights, strict=True)
            ),
        }
    raise ValueError(f"track.beam = {beam!r} is not one of euler, timoshenko")


def greens(ks, amps, odd, x):
    """σ(x) Σ_j a_j exp(-i k_j |x|), σ = sign(x) where `odd`."""
    ax = jnp.abs(x)
    total = sum(a * jnp.exp(-1j * k * ax) for k, a in zip(ks, amps, strict=True))
    return jnp.sign(x) * total if odd else total


def axial_stiffness(rail):
    """EA (1 + i η_r) (N, complex)."""
    return rail.youngs_modulus * (1 + 1j * rail.loss_factor) * rail.area


def axial_wave(rail, omega, kx=0.0):
    """(κ, amplitude) of the axial bar on a longitudinal foundation kx per metre (N/m^2; 0 = free bar):
    u(x) = amplitude exp(-i κ |x|) per unit axial force (m/N), Im κ <= 0."""
    ea = axial_stiffness(rail)
    kappa = _outgoing(jnp.sqrt((rail.mass_per_length * omega**2 - kx) / ea + 0j))
    return kappa, 1 / (2j * kappa * ea)
