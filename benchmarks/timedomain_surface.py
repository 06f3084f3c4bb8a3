"""The time domain's running-surface longitudinal motion (model.rail_longitudinal = "surface") against the
linear model, and the finite modal rail's surface receptance against the exact infinite tracks.

Run from the repository root:  python benchmarks/timedomain_surface.py [--quick]

Prints (1) |H_modal / H_exact| - 1 (%) and the phase (deg) of H_vv and H_ll at 100-1500 Hz: the continuous
validation track (Euler and Timoshenko, 20 m rail, mid-length) against `jc.surface_receptance`, and the BR
discrete track (28 bays) at mid-span and above a sleeper against the exact Floquet receptance, modes to 10
kHz plus the static correction; (2) the harmonics P1, Q1, Omega1, W1 of the time domain at 300-1500 Hz (30
m/s, 0.1 um ripple, 0.1 s settling, 10 m margins; --quick: 300, 800, 1500 Hz) as |sim/lin| - 1 (%) and
arg (deg), against the linear model to first order in V (`validate.convected_response`) and against the
stationary one (`jaxcorr.coupling.response`), both with the steady Carter law and no lag. The systems are
those of tests/timedomain_systems.py (`surface_system`: heavy longitudinal pad damping, so that the rail
ends stay out).
"""

import os
import sys

import jax

jax.config.update("jax_enable_x64", True)
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path[:0] = [ROOT, os.path.join(ROOT, "tests")]

from timedomain_systems import surface_system  # noqa: E402

import jaxcorr as jc  # noqa: E402
from jaxcorr.timedomain import rail_surface as rs  # noqa: E402
from jaxcorr.timedomain import track as trk  # noqa: E402
from jaxcorr.timedomain import validate as va  # noqa: E402

FREQS = np.array([100.0, 300.0, 600.0, 1000.0, 1500.0])


def _row(label, modal, exact):
    ratio = modal / exact
    cells = [f"{100 * (abs(r) - 1):+.2f} % / {np.degrees(np.angle(r)):+.2f}°" for r in ratio]
    print(f"  {label:30s} " + "  ".join(cells))


def receptances():
    print("modal rail / exact, f (Hz) =", ", ".join(f"{f:g}" for f in FREQS))
    omega = 2 * np.pi * FREQS
    cases = [
        (f"continuous {beam}, mid-length", surface_system(beam).track, 20.0, 10.0, 0.0)
        for beam in ("euler", "timoshenko")
    ]
    br = jc.load_preset("grassie_br_concrete")
    for pos, where in ((0.35, "mid-span"), (0.0, "above a sleeper")):
        track = jc.replace(br, {"track.position": pos, "track.pad_longitudinal_damping": 3e5}).track
        cases.append((f"BR discrete, {where}", track, 28 * 0.7, 14.5 * 0.7 + pos, pos))
    for label, track, length, x, x_exact in cases:
        tm = trk.modal_track(track, length, trk.n_modes_for(track, length, 10e3), longitudinal=True)
        h = np.asarray(rs.modal_surface_receptance(track, tm, length, omega, x, x))
        h0 = np.asarray(jc.surface_receptance(track, omega, x_exact, x_exact))
        _row(label + " H_vv", h[:, 0, 0], h0[:, 0, 0])
        _row(label + " H_ll", h[:, 1, 1], h0[:, 1, 1])


def harmonics(quick):
    freqs = np.array([300.0, 800.0, 1500.0]) if quick else np.arange(300.0, 1501.0, 100.0)
    for beam in ("euler", "timoshenko"):
        v = va.validation_table(surface_system(beam), 30.0, freqs)
        print(f"time domain / linear, {beam} (modes {v.plan.n_modes}, dt {v.plan.dt:.3g} s)")
        for i, f in enumerate(freqs):
            conv = "  ".join(
                f"{k} {100 * (abs(v.convected[k][i]) - 1):+.2f} %/{np.degrees(np.angle(v.convected[k][i])):+.2f}°"
                for k in v.sim
            )
            stat = "  ".join(
                f"{k} {100 * v.magnitude_error[k][i]:+.2f} %/{v.phase_error_deg[k][i]:+.2f}°" for k in v.sim
            )
            print(f"  {f:6.0f} Hz  first order in V: {conv}")
            print(f"             stationary:       {stat}")


if __name__ == "__main__":
    receptances()
    harmonics("--quick" in sys.argv)
