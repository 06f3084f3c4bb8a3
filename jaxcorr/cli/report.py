"""Text and CSV layouts of the results the commands print and write: the forecast report and its CSV
columns, the sensitivity table and its CSV columns, the time-domain validation tables. Each function
formats values it is given (NumPy arrays, the result records of the numerical modules) and computes
nothing of the model."""

from typing import Any

import numpy as np

# ---- forecast ------------------------------------------------------------------------------------


def forecast_report(f, traffic, notes: list[str]) -> list[str]:
    """Lines of text of a [`jaxcorr.evolution.Forecast`][jaxcorr.evolution.Forecast]: the traffic, then per
    band its level, growth rate and years/passes to the threshold (and `notes[i]`, e.g. from
    [`jaxcorr.evolution.validity_notes`][jaxcorr.evolution.validity_notes]), then the first band to reach
    it."""
    lines = [
        f"{c.name}: {float(c.passes_per_year):.4g} wheelset passes/year at "
        f"{', '.join(f'{v:g}' for v in c.speeds)} m/s"
        + (f", bogie {list(c.spacings)} m" if c.spacings else "")
        for c in traffic
    ]
    lines.append(
        f"threshold {f.threshold * 1e6:g} um peak (band rms {f.threshold / np.sqrt(2) * 1e6:.3g} um, "
        f"{20 * np.log10(f.threshold / np.sqrt(2) / 1e-6):.1f} dB); "
        f"{float(f.passes_per_year):.4g} wheelset passes/year"
    )
    n = np.shape(f.component_wavelengths)[1]
    lines.append(
        f"bands read by their energy: {n} components each, exponents over {float(f.passages):.4g} wheelset passes"
        if f.band_reading == "energy"
        else "bands read at their centre wavelengths"
    )
    lines.append(
        f"{'band':>4} {'lambda_mm':>9} {'L0_dB':>7} {'L_end_dB':>8} {'dB/year':>9} "
        f"{'years':>10} {'passes':>10}  note"
    )
    for i, k in enumerate(f.bands):
        yrs, passes = float(f.years_to_threshold[i]), float(f.passes_to_threshold[i])
        lines.append(
            f"{k:>4d} {f.wavelengths[i] * 1e3:>9.2f} {float(f.levels[0, i]):>7.1f} "
            f"{float(f.levels[-1, i]):>8.1f} {float(f.rate_db_per_year[i]):>9.4f} "
            f"{yrs:>10.4g} {passes:>10.4g}  {notes[i]}"
        )
    years = np.asarray(f.years_to_threshold)
    if np.all(np.isinf(years)):
        lines.append("no band grows: the threshold is never reached")
    else:
        i = int(np.argmin(years))
        lines.append(
            f"first to the threshold: band {f.bands[i]} ({f.wavelengths[i] * 1e3:.3g} mm) "
            f"after {years[i]:.4g} years ({float(f.passes_to_threshold[i]):.4g} wheelset passes)"
            + (f"; outside the model's validity there ({notes[i]}, see the note column)" if notes[i] else "")
        )
    return lines


def forecast_columns(f, iso_limit_db, traffic=()) -> dict[str, Any]:
    """CSV columns of a forecast: one row per band, the levels after each year as columns, the ISO 3095
    limit `iso_limit_db` (dB per band, NaN outside its range), `passages` (the wheelset passages of the
    mix over the forecast, the N of the band exponents), and with `traffic` each class's growth exponent
    per wheelset passage (Müller's Re lambda, of the band as read) and its Cologne Egg G_f per passage."""
    cols = {
        "band": f.bands,
        "wavelength_m": f.wavelengths,
        "iso3095_limit_db": iso_limit_db,
        "rate_db_per_year": f.rate_db_per_year,
        "years_to_threshold": f.years_to_threshold,
        "passes_to_threshold": f.passes_to_threshold,
        "passages": np.full(np.shape(f.bands), float(f.passages)),
    }
    for i, c in enumerate(traffic or ()):
        key = "".join(ch if ch.isalnum() else "_" for ch in c.name.lower())
        cols[f"exponent_per_pass_{key}"] = f.exponents[i]
        cols[f"gf_per_pass_{key}"] = f.growth_rate_gf[i]
    cols.update({f"level_db_year_{int(y)}": f.levels[i] for i, y in enumerate(np.asarray(f.years))})
    return cols


# ---- sensitivity ---------------------------------------------------------------------------------


def sensitivity_columns(s) -> dict[str, Any]:
    """{column name: values} of a [`jaxcorr.sensitivities.Sensitivity`][jaxcorr.sensitivities.Sensitivity] for
    a CSV file."""
    return {
        "path": list(s.paths),
        "value": s.values,
        "gradient": s.gradient,
        "fd_gradient": s.fd_gradient,
        "elasticity": s.elasticity,
        "lambda_gradient_m": s.lambda_gradient,
        "fd_lambda_gradient_m": s.fd_lambda_gradient,
        "lambda_elasticity": s.lambda_elasticity,
    }


def sensitivity_table(s, top: int | None = None) -> str:
    """The ranked table of a [`jaxcorr.sensitivities.Sensitivity`][jaxcorr.sensitivities.Sensitivity] as text
    (top rows only if `top`)."""
    lines = [
        f"worst growth g = {s.worst:.5g} W at lambda* = {s.wavelength * 1e3:.4g} mm",
        f"{'parameter':<28} {'value':>11} {'dg/dp':>12} {'FD':>12} {'elast. g':>9} {'elast. lam*':>11}",
    ]
    n = len(s.paths) if top is None else min(top, len(s.paths))
    for i in range(n):
        lines.append(
            f"{s.paths[i]:<28} {s.values[i]:>11.4g} {s.gradient[i]:>12.4g} "
            f"{s.fd_gradient[i]:>12.4g} {s.elasticity[i]:>9.3f} {s.lambda_elasticity[i]:>11.3f}"
        )
    return "\n".join(lines)


# ---- time-domain validation ----------------------------------------------------------------------


def validation_rows(v) -> list[str]:
    """Text rows of a [`jaxcorr.timedomain.validate.Validation`][jaxcorr.timedomain.validate.Validation] table
    (magnitude error %, phase error deg) for one wheel."""
    head = f"{'f (Hz)':>7} {'lambda (mm)':>11} " + " ".join(
        f"{k.upper() + ' %':>8} {k.upper() + ' deg':>9}" for k in v.sim
    )
    if v.doppler is not None:
        head += f" {'Doppler %':>9} {'deg':>6}"
    if v.moving:
        head += f" {'P1 vs moving-load bogie %':>25} {'deg':>6}"
    rows = [head]
    for i, f in enumerate(v.frequency_hz):
        row = f"{f:7.0f} {v.wavelength[i] * 1e3:11.2f} " + " ".join(
            f"{v.magnitude_error[k][i] * 100:8.3f} {v.phase_error_deg[k][i]:9.3f}" for k in v.sim
        )
        if v.doppler is not None:
            row += f" {v.doppler[0][i] * 100:9.4f} {v.doppler[1][i]:6.3f}"
        if v.moving:
            r = v.moving["p1"][i]
            row += f" {(abs(r) - 1) * 100:25.3f} {np.degrees(np.angle(r)):6.3f}"
        rows.append(row)
    return rows


def wheel_tables(v) -> list[tuple[str, Any]]:
    """[(label, one-wheel Validation)]: [("", v)] for one wheel; per wheel j of a several-wheel table
    ("wheel j, s_j = .. m behind the leading one", its columns)."""
    if np.ndim(v.sim["p1"]) == 1:
        return [("", v)]
    return [
        (
            f"wheel {j}, {s:g} m behind the leading one (vs jaxcorr.bogie)",
            v._replace(
                **{
                    f: {k: d[k][:, j] for k in d}
                    for f, d in (
                        ("sim", v.sim),
                        ("linear", v.linear),
                        ("magnitude_error", v.magnitude_error),
                        ("phase_error_deg", v.phase_error_deg),
                        ("moving", v.moving or {}),
                    )
                }
            ),
        )
        for j, s in enumerate(v.plan.wheel_offsets)
    ]


def validation_columns(v) -> dict[str, Any]:
    """CSV columns of a validation table (several wheels: each quantity's columns with a suffix _j)."""
    cols = {"frequency_hz": v.frequency_hz, "wavelength_m": v.wavelength}
    tables = wheel_tables(v)
    for j, (_, t) in enumerate(tables):
        end = "" if len(tables) == 1 else f"_{j}"
        for k in t.sim:
            cols[f"{k}_sim_re{end}"], cols[f"{k}_sim_im{end}"] = t.sim[k].real, t.sim[k].imag
            cols[f"{k}_linear_re{end}"], cols[f"{k}_linear_im{end}"] = t.linear[k].real, t.linear[k].imag
            cols[f"{k}_magnitude_error{end}"] = t.magnitude_error[k]
            cols[f"{k}_phase_error_deg{end}"] = t.phase_error_deg[k]
            if t.moving:
                cols[f"{k}_moving_magnitude_error{end}"] = np.abs(t.moving[k]) - 1
                cols[f"{k}_moving_phase_error_deg{end}"] = np.degrees(np.angle(t.moving[k]))
            if getattr(t, "patch", None):
                cols[f"{k}_patch_magnitude_error{end}"] = np.abs(t.patch[k]) - 1
                cols[f"{k}_patch_phase_error_deg{end}"] = np.degrees(np.angle(t.patch[k]))
    if v.doppler is not None:
        cols["doppler_magnitude_error"], cols["doppler_phase_deg"] = v.doppler
    return cols


def nonlinearity_rows(
    n, multiples, frequency_hz: float, wavelength: float, loss_amplitude: float, normal_load: float
) -> list[str]:
    """Text rows of the departure from linearity
    ([`jaxcorr.timedomain.validate.nonlinearity`][jaxcorr.timedomain.validate.nonlinearity] result `n`) at one
    frequency (Hz, wavelength in m), for ripples that are `multiples` of `loss_amplitude` (m), the amplitude
    at which the linear |P1| reaches P0 = `normal_load` (N)."""
    rows = [
        (
            f"at {frequency_hz:g} Hz (lambda = {wavelength * 1e3:.2f} mm) the linear |P1| reaches P0 "
            f"for Delta = {loss_amplitude * 1e6:.2f} um"
        ),
        (
            f"{'Delta/that':>10} {'Delta (um)':>10} {'loss of contact %':>17} {'|P1|/lin':>8} "
            f"{'arg deg':>7} {'P min/P0':>8} {'P max/P0':>8} {'mean P shift %':>14} {'|W1|/lin':>8}"
        ),
    ]
    for i, m in enumerate(multiples):
        rows.append(
            f"{m:10.2f} {n.amplitude[i] * 1e6:10.3f} {n.contact_loss[i] * 100:17.1f} "
            f"{abs(n.p1_ratio[i]):8.3f} {np.degrees(np.angle(n.p1_ratio[i])):7.2f} "
            f"{n.p_min[i] / normal_load:8.3f} {n.p_max[i] / normal_load:8.3f} "
            f"{n.mean_shift[i] / normal_load * 100:14.3f} {abs(n.w1_ratio[i]):8.3f}"
        )
    return rows
