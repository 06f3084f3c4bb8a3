"""`jaxcorr map` (a speed-wavelength growth map) and `jaxcorr receptance` (the track receptance of a
preset)."""

import time

import numpy as np

from ..growth import growth_map
from ..outputs import write_csv, write_map_data
from ..plots import map_figure, receptance_figure, save_figure, system_label, tail_valid_hz
from ..receptances import receptance_curves
from ..sweep import map_chunked
from .args import FIGURE_EXTENSIONS, check_chunk_points, check_out, load, parse_range, usage_errors


def cmd_map(args) -> None:
    speeds = parse_range(args.speeds, "--speeds")
    wavelengths = parse_range(args.wavelengths_mm, "--wavelengths-mm", 1e-3)
    check_out(args.out, FIGURE_EXTENSIONS, "--out")
    if args.data:
        check_out(args.data, (".csv", ".npz"), "--data")
    check_chunk_points(args.chunk_points)
    system = load(args)

    t0 = time.perf_counter()
    with usage_errors():
        if args.devices is not None or speeds.size * wavelengths.size > args.chunk_points:
            m = map_chunked(
                system,
                speeds,
                wavelengths,
                chunk_points=args.chunk_points,
                n_devices=args.devices,
                progress=True,
            )
        else:
            m = growth_map(system, speeds, wavelengths)
            m.re_w1.block_until_ready()
    elapsed = time.perf_counter() - t0
    fig = map_figure(m, f"{args.preset}: {system_label(system)}", valid_hz=tail_valid_hz(system.track))
    written = write_map_data(args.data, m) if args.data else []
    save_figure(fig, args.out)
    written.append(args.out)
    i = int(np.argmin(np.asarray(m.min_re_w1)))
    print(
        f"{len(speeds)} x {len(wavelengths)} map in {elapsed:.2f} s (incl. compilation). "
        f"Worst growth: min Re(W1) = {float(m.min_re_w1[i]):.4g} W at V = {speeds[i]:.4g} m/s, "
        f"lambda* = {float(m.dominant_wavelength[i]) * 1e3:.4g} mm, "
        f"f* = {float(m.dominant_frequency[i]):.4g} Hz"
    )
    print("wrote " + ", ".join(written))


def receptance_columns(freq, curves) -> dict:
    """CSV columns: the frequency (Hz) and the real and imaginary parts of each curve (m/N)."""
    cols = {"frequency_hz": freq}
    for label, h in curves.items():
        key = label.replace(" ", "_").replace("-", "_")
        cols[f"re_h_{key}_m_per_N"], cols[f"im_h_{key}_m_per_N"] = h.real, h.imag
    return cols


def cmd_receptance(args) -> None:
    freq = parse_range(args.freq_hz, "--freq-hz")
    freq = np.geomspace(freq[0], freq[-1], len(freq))
    check_out(args.out, FIGURE_EXTENSIONS, "--out")
    if args.data:
        check_out(args.data, (".csv",), "--data")
    system = load(args)

    with usage_errors():
        curves = {k: np.asarray(v) for k, v in receptance_curves(system.track, 2 * np.pi * freq).items()}
    fig = receptance_figure(freq, curves, f"{args.preset}: {type(system.track).__name__}")
    written = []
    if args.data:
        write_csv(args.data, receptance_columns(freq, curves))
        written.append(args.data)
    save_figure(fig, args.out)
    written.append(args.out)
    for label, h in curves.items():
        k = int(np.argmax(np.abs(h)))
        print(f"{label}: largest |H| = {np.abs(h[k]):.3g} m/N at {freq[k]:.4g} Hz")
    print("wrote " + ", ".join(written))
