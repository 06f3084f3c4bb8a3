"""`jaxcorr forecast`: roughness spectra by year under a traffic mix, and years to the grinding
threshold per one-third-octave band ([`jaxcorr.evolution`][jaxcorr.evolution])."""

import time

import numpy as np

from .. import evolution as ev
from ..outputs import write_csv
from ..plots import forecast_figure, save_figure
from ..roughness import ISO3095_BANDS, ISO3095_LEVELS_DB, ISO3095_WAVELENGTHS, iso3095_limit
from .args import FIGURE_EXTENSIONS, UsageError, check_in, check_out, load, usage_errors
from .report import forecast_columns, forecast_report


def parse_bands(text: str) -> list[int]:
    """'K0:K1' -> the band indices K1, K1 - 1, ..., K0 (long wavelengths first)."""
    try:
        k0, k1 = (int(v) for v in text.split(":"))
    except ValueError:
        raise UsageError(f"--bands must be K0:K1 (integers, e.g. -5:16), got '{text}'") from None
    if not (-30 <= k0 <= k1 <= 30):
        raise UsageError(f"--bands = '{text}': need -30 <= K0 <= K1 <= 30")
    return list(range(k1, k0 - 1, -1))


def iso_limit_column(bands) -> list[float]:
    """The ISO 3095 limit (dB) per band, NaN outside the bands it defines."""
    return [float(iso3095_limit([k])[0]) if k in ISO3095_BANDS else np.nan for k in bands]


def cmd_forecast(args) -> None:
    bands = parse_bands(args.bands)
    if args.years < 1:
        raise UsageError(f"--years = {args.years} must be >= 1")
    if not 0 < args.threshold_um < 1e6:
        raise UsageError(f"--threshold-um = {args.threshold_um} must be > 0")
    check_in(args.traffic, "--traffic")
    check_in(args.roughness, "--roughness")
    check_out(args.out, FIGURE_EXTENSIONS, "--out")
    if args.data:
        check_out(args.data, (".csv",), "--data")
    system = load(args)

    with usage_errors():
        traffic, law = ev.read_traffic(args.traffic or ev.example_traffic_path(), system)
        levels = ev.initial_levels(bands, args.roughness)
        t0 = time.perf_counter()
        f = ev.forecast(
            traffic, bands, levels, args.years, args.threshold_um * 1e-6, law, band_reading=args.band_reading
        )
    print(
        f"{args.years}-year forecast, {len(bands)} bands, {len(traffic)} classes in "
        f"{time.perf_counter() - t0:.2f} s (incl. compilation)"
    )
    print("\n".join(forecast_report(f, traffic, ev.validity_notes(traffic, f.wavelengths))))
    threshold_db = 20 * np.log10(f.threshold / np.sqrt(2) / 1e-6)
    fig = forecast_figure(
        f.wavelengths,
        f.years,
        f.levels,
        ISO3095_WAVELENGTHS,
        ISO3095_LEVELS_DB,
        threshold_db,
        f"{args.preset}: {type(law).__name__}, {', '.join(c.name for c in traffic)}",
    )
    written = []
    if args.data:
        write_csv(args.data, forecast_columns(f, iso_limit_column(f.bands), traffic))
        written.append(args.data)
    save_figure(fig, args.out)
    written.append(args.out)
    print("wrote " + ", ".join(written))
