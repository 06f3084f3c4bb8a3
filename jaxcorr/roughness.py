"""Roughness level spectra in one-third-octave bands (Johansson & Nielsen 2007, eqs 1–2), from a measured
profile and back to a synthetic random-phase profile; the ISO 3095:2013 rail roughness limit spectrum;
the contact filter (successive averaging over the contact length, Johansson & Nielsen
Sec 3.2).

Bands: L_k = 20 log10(r_k / 1 um), r_k the rms of the profile in the band with centre wavelength
lambda_k = 0.01 * 10^(k/10) m (eq 2; they use k = -10 ... 15). Band k holds the wavelengths whose
10 log10(lambda / 0.01 m) rounds to k, i.e. [lambda_k 10^-0.05, lambda_k 10^0.05): the bands tile the
wavelength axis, so the band energies of a profile add up to its variance (Parseval).

Spectral analysis is an FFT of the whole profile (rectangular window, the mean or the linear trend
removed), each FFT bin assigned to the band its wavelength falls in. A profile sampled at uneven
positions is first resampled by linear interpolation onto a uniform grid with the same number of
points over the same length (linear interpolation is a mild low-pass filter at wavelengths near twice the
spacing: say so when you report levels of bands close to it).
"""

import jax.numpy as jnp
import numpy as np

from ._checks import check_bands, check_finite, check_positive
from ._csvread import read_rows

REFERENCE_RMS = 1e-6  # m, the reference of the level in dB (eq 1)

# ISO 3095:2013 rail roughness limit, dB re 1 um, at the nominal one-third-octave centre wavelengths (m)
ISO3095_WAVELENGTHS = (
    0.4,
    0.315,
    0.25,
    0.2,
    0.16,
    0.125,
    0.1,
    0.08,
    0.063,
    0.05,
    0.04,
    0.0315,
    0.025,
    0.02,
    0.016,
    0.0125,
    0.01,
    0.008,
    0.0063,
    0.005,
    0.004,
    0.00315,
)
ISO3095_LEVELS_DB = (
    17.1,
    15.0,
    13.0,
    11.0,
    9.0,
    7.0,
    4.9,
    2.9,
    0.9,
    -1.1,
    -3.2,
    -5.0,
    -5.6,
    -6.2,
    -6.8,
    -7.4,
    -8.0,
    -8.6,
    -9.2,
    -9.8,
    -10.4,
    -11.0,
)


def band_index(wavelength):
    """The one-third-octave band k whose centre 0.01 * 10^(k/10) m is nearest (in log) to `wavelength`
    (m); nominal ISO centre wavelengths map to their band."""
    return np.floor(10 * np.log10(np.asarray(wavelength, dtype=float) / 0.01) + 0.5).astype(int)


ISO3095_BANDS = tuple(int(k) for k in band_index(ISO3095_WAVELENGTHS))


def band_wavelengths(bands):
    """Exact centre wavelengths lambda_k = 0.01 * 10^(k/10) (m) of band indices `bands` (eq 2)."""
    return 0.01 * 10.0 ** (np.asarray(bands, dtype=float) / 10)


def band_edges(bands):
    """(lower, upper) wavelength edges (m) of the bands, lambda_k 10^(-+1/20)."""
    k = np.asarray(bands, dtype=float)
    return 0.01 * 10.0 ** ((k - 0.5) / 10), 0.01 * 10.0 ** ((k + 0.5) / 10)


def level_db(rms):
    """Roughness level 20 log10(r / 1 um) (dB) of an rms value r (m), eq 1."""
    return 20 * jnp.log10(rms / REFERENCE_RMS)


def rms_from_level(level):
    """rms value (m) of a level (dB re 1 um), the inverse of [`level_db`][jaxcorr.roughness.level_db]."""
    return REFERENCE_RMS * 10.0 ** (jnp.asarray(level) / 20)


def iso3095_limit(bands=ISO3095_BANDS):
    """ISO 3095:2013 limit levels (dB re 1 um) for band indices `bands` (-5 ... 16, i.e. 3.15 mm to
    400 mm); ValueError outside the table.

    Example:

    ```python
    import jaxcorr as jc

    print(jc.iso3095_limit([10, 0, -5]))  # dB re 1 um at 100 mm, 10 mm and 3.15 mm
    ```
    """
    table = dict(zip(ISO3095_BANDS, ISO3095_LEVELS_DB, strict=False))
    bands = check_bands("bands", bands).tolist()
    missing = [k for k in bands if k not in table]
    if missing:
        raise ValueError(
            f"ISO 3095 gives no limit for band(s) {missing}: its table covers bands "
            f"{min(table)} ... {max(table)} (3.15 mm to 400 mm)"
        )
    return np.array([table[k] for k in bands])


def read_profile_csv(path, min_points=2):
    """Read a rail profile CSV: two numeric columns, position (m) and surface height (m); an optional
    header row and '#' comment lines (the rules of every numeric table jaxcorr reads). Positions must be
    finite and strictly increasing, with at least `min_points` rows. Returns (x, z) NumPy arrays (m)."""
    data = read_rows(path, 2, "two", "position in m, height in m", "rail profile")
    x, z = data[:, 0], data[:, 1]
    if x.size < min_points or not np.all(np.isfinite(data)) or np.any(np.diff(x) <= 0):
        raise ValueError(
            f"{path}: need >= {min_points} rows of finite values with strictly increasing positions "
            f"(got {x.size} rows)"
        )
    return x, z


def uniform(x, z, rtol=1e-6):
    """(spacing, heights) on a uniform grid: unchanged when the spacing of `x` (m) varies by less than
    `rtol`, otherwise `z` linearly interpolated onto len(x) points from x[0] to x[-1]."""
    x, z = np.asarray(x, dtype=float), np.asarray(z, dtype=float)
    dx = np.diff(x)
    spacing = (x[-1] - x[0]) / (x.size - 1)
    if np.max(np.abs(dx - spacing)) <= rtol * spacing:
        return spacing, z
    return spacing, np.interp(x[0] + spacing * np.arange(x.size), x, z)


def _bin_bands(n, spacing):
    """Band index of each one-sided FFT bin j = 1 ... n//2 of n samples at `spacing` (m), and the
    bin weights (2, or 1 for the Nyquist bin of even n) of the one-sided Parseval sum."""
    j = np.arange(1, n // 2 + 1)
    weights = np.full(j.size, 2.0)
    if n % 2 == 0:
        weights[-1] = 1.0
    return band_index(n * spacing / j), weights


def resolved_bands(n, spacing):
    """Band indices that hold at least one FFT bin of a profile of n samples at `spacing` (m)."""
    return np.unique(_bin_bands(n, spacing)[0])


def band_levels(z, spacing, bands, detrend="linear"):
    """One-third-octave roughness levels L_k (dB re 1 um) of a uniformly sampled profile.

    z: heights (m), shape (n,); spacing: sample distance (m); bands: band indices k; detrend: "linear"
    (remove the least-squares line), "mean" or "none". r_k^2 is the sum of the one-sided FFT energies
    of the bins in band k, so that sum_k r_k^2 over all bands = variance of the detrended profile.
    ValueError for a band the profile does not resolve (no FFT bin in it).

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    bands = np.arange(0, 10)  # k: 10 mm ... 80 mm
    x, z = jc.synthetic_profile(np.full(10, 5.0), bands, 20.0, 0.001)  # 5 dB re 1 um in each band
    print(jc.band_levels(z, 0.001, bands))  # 5 dB back, to round-off
    ```
    """
    check_finite("z", z, "m")
    check_positive("spacing", spacing, "m")
    bands = check_bands("bands", bands)
    z = jnp.asarray(z)
    n = z.shape[0]
    if detrend not in ("linear", "mean", "none"):
        raise ValueError(f"detrend = {detrend!r} is not one of linear, mean, none")
    if detrend != "none":
        t = jnp.arange(n, dtype=z.dtype) - (n - 1) / 2
        z = z - jnp.mean(z)
        if detrend == "linear":
            z = z - t * jnp.sum(t * z) / jnp.sum(t * t)
    bins, weights = _bin_bands(n, spacing)
    missing = sorted(set(bands.tolist()) - set(bins.tolist()))
    if missing:
        have = resolved_bands(n, spacing)
        raise ValueError(
            f"the profile ({n} points at {spacing:g} m) resolves bands {have.min()} ... "
            f"{have.max()}, not band(s) {missing}"
        )
    energy = jnp.abs(jnp.fft.rfft(z)[1:]) ** 2 * jnp.asarray(weights) / n**2
    membership = jnp.asarray(bins[None, :] == bands[:, None], dtype=energy.dtype)
    return level_db(jnp.sqrt(membership @ energy))


def profile_levels(x, z, bands, detrend="linear"):
    """[`band_levels`][jaxcorr.roughness.band_levels] of a profile at positions x (m, uniform or not; see
    [`uniform`][jaxcorr.roughness.uniform])."""
    spacing, zu = uniform(x, z)
    return band_levels(zu, spacing, bands, detrend)


def synthetic_profile(levels, bands, length, spacing, seed=0):
    """A random-phase profile whose one-third-octave levels are `levels` (dB re 1 um) in `bands`.

    Each band's energy r_k^2 is shared equally among the FFT bins of the band, each bin with a random
    phase (NumPy generator seeded with `seed`); other wavelengths are absent. length, spacing: of the
    profile (m). Returns (x, z) in m; [`band_levels`][jaxcorr.roughness.band_levels] of it gives `levels` back
    to round-off.

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    x, z = jc.synthetic_profile(np.array([10.0, 5.0]), np.array([5, 6]), 10.0, 0.001)  # 10 m at 1 mm
    print(x.shape, z.std())  # heights z (m) at positions x (m)
    ```
    """
    check_finite("levels", levels, "dB")
    check_positive("length", length, "m")
    check_positive("spacing", spacing, "m")
    check_bands("bands", bands)
    n = int(round(length / spacing))
    bins, weights = _bin_bands(n, spacing)
    bands = np.atleast_1d(np.asarray(bands, dtype=int))
    levels = np.broadcast_to(np.asarray(levels, dtype=float), bands.shape)
    rng = np.random.default_rng(seed)
    spectrum = np.zeros(n // 2 + 1, dtype=complex)
    for k, level in zip(bands, levels, strict=False):
        sel = np.nonzero(bins == k)[0]
        if sel.size == 0:
            raise ValueError(f"a profile of {n} points at {spacing:g} m has no wavelength in band {k}")
        rms = REFERENCE_RMS * 10 ** (level / 20)
        phase = np.exp(2j * np.pi * rng.random(sel.size))
        nyquist = weights[sel] == 1
        phase[nyquist] = np.sign(phase[nyquist].real + 0.5)  # the Nyquist bin of a real signal is real
        spectrum[sel + 1] = n * rms / np.sqrt(sel.size * weights[sel]) * phase
    return spacing * np.arange(n), np.fft.irfft(spectrum, n=n)


def contact_filter(wavelength, length):
    """Amplitude transfer of the average over a length `length` (m) at `wavelength` (m):
    |sin(pi l / lambda) / (pi l / lambda)| (-)."""
    x = jnp.asarray(length) / jnp.asarray(wavelength)
    return jnp.abs(jnp.sinc(x))


def contact_filter_db(bands, length, points=64):
    """The contact filter of each band in dB (<= 0): 10 log10 of the mean |H|^2 over the band,
    log-spaced `points` across it (finite also for the bands that hold a zero of H)."""
    lo, hi = band_edges(bands)
    u = (np.arange(points) + 0.5) / points
    lam = lo[:, None] * (hi / lo)[:, None] ** u[None, :]
    return 10 * jnp.log10(jnp.mean(contact_filter(lam, length) ** 2, axis=-1))


def moving_average(z, spacing, length):
    """The profile averaged over a window of the odd number of samples nearest to `length` (m),
    centred, periodic at the ends (the successive averaging of Johansson & Nielsen's contact filter).
    Its transfer at wavenumber k is sin(M k dx / 2) / (M sin(k dx / 2)) for M samples of dx."""
    m = 2 * int(round(length / (2 * spacing))) + 1
    z = jnp.asarray(z)
    half = m // 2
    padded = jnp.concatenate([z[-half:], z, z[:half]]) if half else z
    return jnp.convolve(padded, jnp.ones(m) / m, mode="valid")


__all__ = [
    "REFERENCE_RMS",
    "ISO3095_WAVELENGTHS",
    "ISO3095_LEVELS_DB",
    "ISO3095_BANDS",
    "band_index",
    "band_wavelengths",
    "band_edges",
    "level_db",
    "rms_from_level",
    "iso3095_limit",
    "read_profile_csv",
    "uniform",
    "resolved_bands",
    "band_levels",
    "profile_levels",
    "synthetic_profile",
    "contact_filter",
    "contact_filter_db",
    "moving_average",
]
