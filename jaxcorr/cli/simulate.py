"""`jaxcorr simulate`: a time-domain pass with nonlinear contact and the wear iteration
([`jaxcorr.timedomain`][jaxcorr.timedomain]), or with `--validate` its agreement with the linear
frequency-domain model and the departure from linearity."""

import dataclasses
import time

import numpy as np

from ..bogie import check_spacings
from ..outputs import write_csv, write_npz
from ..plots import quantity, save_figure, simulation_figure, system_label
from ..roughness import read_profile_csv
from ..timedomain import study
from ..timedomain import validate as va
from .args import FIGURE_EXTENSIONS, UsageError, check_out, load, parse_range, usage_errors
from .report import nonlinearity_rows, validation_columns, validation_rows, wheel_tables
from .resources import check_memory, simulate_estimate

NONLINEARITY_HZ = 1000.0  # frequency of the departure-from-linearity table
NONLINEARITY_MULTIPLES = (0.01, 0.5, 1.0, 1.5, 2.0, 4.0)  # ripples, in units of the contact-loss amplitude
# --validate ripple (m); transient_fastsim: its wear is linear over a narrower range (the stick/slip
# state of single elements at the slip-zone boundary switches within a 0.1 um ripple on 32 x 32 elements:
# on the test track of docs/timedomain.md W1 is 5.7 % and 8.2 % off the linear model at 800 and 1500 Hz,
# 0.13 % and 0.48 % at 0.01 um)
VALIDATE_RIPPLE = {"transient_fastsim": 1e-8}
VALIDATE_RIPPLE_DEFAULT = 1e-7


def parse_ripple(text: str) -> tuple[float, float]:
    """'WAVELENGTH:AMPLITUDE' in mm -> (wavelength, amplitude) in m."""
    try:
        lam, amp = (float(v) for v in text.split(":"))
    except ValueError:
        raise UsageError(f"--ripple-mm must be WAVELENGTH:AMPLITUDE in mm, got '{text}'") from None
    if not (0 < lam < 1e4 and 0 < amp < lam):
        raise UsageError(f"--ripple-mm = '{text}': need 0 < AMPLITUDE < WAVELENGTH (mm)")
    return lam * 1e-3, amp * 1e-3


def parse_offsets(text: str) -> tuple[float, ...]:
    """'S0,S1,...' (m) -> the checked wheel offsets."""
    try:
        return check_spacings([float(v) for v in text.split(",")])
    except ValueError as err:
        raise UsageError(f"--wheel-offsets = '{text}': {err}") from None


def cmd_simulate(args) -> None:
    if not (args.speed > 0 and args.f_max_hz > 0 and args.passes >= 0 and args.iterations >= 1):
        raise UsageError(
            f"need --speed > 0, --f-max-hz > 0, --passes >= 0 and --iterations >= 1; got --speed "
            f"{args.speed:g}, --f-max-hz {args.f_max_hz:g}, --passes {args.passes:g}, --iterations {args.iterations}"
        )
    if args.travel_m is not None and not 0 < args.travel_m < 1e5:
        raise UsageError(f"--travel-m = {args.travel_m} must be > 0 (m)")
    freq = None
    if args.validate:
        freq = parse_range(args.freq_hz, "--freq-hz")
        if args.data:
            check_out(args.data, (".csv",), "--data")
    else:
        if not args.out:
            raise UsageError("--out is required (or give --validate)")
        check_out(args.out, FIGURE_EXTENSIONS, "--out")
        if args.data:
            check_out(args.data, (".npz",), "--data")
    ripple = parse_ripple(args.ripple_mm) if args.ripple_mm else None
    offsets = parse_offsets(args.wheel_offsets)
    with usage_errors():
        roughness = read_profile_csv(args.roughness) if args.roughness else None
    system = load(args)
    if not args.validate:
        travel = args.travel_m or default_travel(system)
        with usage_errors():
            estimate = simulate_estimate(system.track, args.speed, travel, args.f_max_hz, offsets)
        check_memory("simulate", *estimate, args.force, "simulate a shorter --travel-m or a lower --f-max-hz")
    with usage_errors():
        if args.validate:
            validate(args, system, freq, offsets)
        else:
            simulate(args, system, ripple, roughness, offsets)


def validate(args, system, freq, offsets) -> None:
    track = va.smeared(system.track)
    if track is not system.track:
        print(
            "discrete track: validating on its smeared (continuous) equivalent, where the linear "
            "model's stationary receptance applies"
        )
    system = dataclasses.replace(system, track=track)
    amplitude = VALIDATE_RIPPLE.get(args.creep_law, VALIDATE_RIPPLE_DEFAULT)
    print(f"[1/2] {len(freq)} passes at {args.speed:g} m/s, ripple {amplitude * 1e6:g} um ...", flush=True)
    t0 = time.perf_counter()
    v = va.validation_table(
        system,
        args.speed,
        freq,
        amplitude=amplitude,
        creep_law=args.creep_law,
        f_max_hz=args.f_max_hz,
        wheel_offsets=offsets,
    )
    print(
        f"time-domain ({args.creep_law}) vs linear model ({v.reference}): |X1_sim|/|X1_lin| - 1 (%), "
        f"arg(X1_sim/X1_lin) (deg); {time.perf_counter() - t0:.1f} s"
    )
    for label, table in wheel_tables(v):
        print("\n".join(([label] if label else []) + validation_rows(table)))
    print("[2/2] departure from linearity (carter law) ...", flush=True)
    lam = args.speed / NONLINEARITY_HZ
    a_loss = va.contact_loss_amplitude(system, args.speed, lam)
    n = va.nonlinearity(
        system, args.speed, lam, np.asarray(NONLINEARITY_MULTIPLES) * a_loss, settle_time=0.1, margin=10.0
    )
    print(
        "\n".join(
            nonlinearity_rows(
                n, NONLINEARITY_MULTIPLES, NONLINEARITY_HZ, lam, a_loss, float(system.contact.normal_load)
            )
        )
    )
    if args.data:
        write_csv(args.data, validation_columns(v))
        print(f"wrote {args.data}")


def default_travel(system) -> float:
    """The distance a pass travels without --travel-m: 30 bays (m)."""
    return 30 * float(getattr(system.track, "spacing", 0.7))


def simulate(args, system, ripple, roughness, offsets) -> None:
    travel = args.travel_m or default_travel(system)
    t0 = time.perf_counter()
    print(
        f"simulating {travel:.4g} m at {args.speed:g} m/s"
        + (f", {len(offsets)} wheels at {', '.join(f'{o:g}' for o in offsets)} m" if len(offsets) > 1 else "")
        + (
            f", wear loop of {args.passes:g} passages in {args.iterations} iteration(s)"
            if args.passes
            else ""
        )
        + " ...",
        flush=True,
    )

    def progress(i, n, rms):
        print(
            f"wear iteration {i}/{n}: rms profile {rms * 1e6:.4g} um ({time.perf_counter() - t0:.1f} s)",
            flush=True,
        )

    plan, out = study.run(
        system,
        args.speed,
        travel,
        ripple,
        roughness,
        args.passes,
        args.iterations,
        progress,
        creep_law=args.creep_law,
        f_max_hz=args.f_max_hz,
        wheel_offsets=offsets,
    )
    label = system_label(system, skip=("lag",))
    wheels = (
        f"; wheels at {', '.join(f'{o:g}' for o in offsets)} m behind the leading one (blue, orange, ...)"
        if len(offsets) > 1
        else ""
    )
    fig = simulation_figure(out, f"{args.preset}: {quantity('V', args.speed)}, {label}{wheels}")
    written = []
    if args.data:
        write_npz(args.data, out)
        written.append(args.data)
    save_figure(fig, args.out)
    written.append(args.out)
    p = out["normal_force"][out["x_m"] >= out["settle_m"]]
    print(
        f"{plan.n_steps} steps of {plan.dt * 1e6:.3g} us, {plan.n_modes} rail modes, "
        f"{time.perf_counter() - t0:.1f} s; P {p.min() / 1e3:.4g}-{p.max() / 1e3:.4g} kN, "
        f"loss of contact {100 * (p <= 0).mean():.3g} % of the settled pass"
    )
    print("wrote " + ", ".join(written))
