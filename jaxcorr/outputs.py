"""Writing results: CSV and NPZ tables and figures, each written to a temporary file in the target
folder and renamed into place, so an interrupted or failed command leaves no partial file."""

import os
import tempfile

import numpy as np


def atomic_write(path, write):
    """Call `write(tmp)` on a temporary file beside `path`, then rename it onto `path`; on any error
    the temporary file is removed and `path` is left as it was. A missing folder of `path` is created,
    parents included (the command line's one rule for output folders)."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".jaxcorr-", suffix=os.path.splitext(path)[1])
    os.close(fd)
    try:
        write(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def write_csv(path, columns):
    """Write equal-length 1-D `columns` ({name: array}) as a plain CSV with one header row (SI units
    in the column names); numbers with 10 significant digits, text columns (e.g. parameter paths) as is,
    a text holding a comma, a double quote or a line break in double quotes (RFC 4180)."""
    names = list(columns)
    cols = [np.asarray(columns[n]).ravel() for n in names]
    text = [c.dtype.kind in "USO" for c in cols]

    def field(v):
        v = str(v)
        return '"' + v.replace('"', '""') + '"' if any(ch in v for ch in ',"\n\r') else v

    rows = zip(
        *[
            [field(v) for v in c] if t else [f"{v:.10g}" for v in c.astype(float)]
            for c, t in zip(cols, text, strict=False)
        ],
        strict=False,
    )

    def write(tmp):
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(",".join(names) + "\n")
            fh.writelines(",".join(str(v) for v in row) + "\n" for row in rows)

    atomic_write(path, write)


def write_text(path, text):
    """Write `text` (str) as a UTF-8 text file."""

    def write(tmp):
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)

    atomic_write(path, write)


def write_npz(path, arrays):
    """Write `arrays` ({name: array}) to a compressed NPZ file."""

    def write(tmp):
        with open(tmp, "wb") as fh:
            np.savez_compressed(fh, **{k: np.asarray(v) for k, v in arrays.items()})

    atomic_write(path, write)


def map_columns(m):
    """Long-format columns of a GrowthMap grid: one row per (speed, wavelength)."""
    v, lam = np.meshgrid(np.asarray(m.speeds), np.asarray(m.wavelengths), indexing="ij")
    return {"speed_m_s": v, "wavelength_m": lam, "frequency_hz": v / lam, "re_w1_W": np.asarray(m.re_w1)}


def dominant_columns(m):
    """Per-speed columns of a GrowthMap: `λ*`, `f*` and the minimum of Re(W1)."""
    return {
        "speed_m_s": m.speeds,
        "dominant_wavelength_m": m.dominant_wavelength,
        "dominant_frequency_hz": m.dominant_frequency,
        "min_re_w1_W": m.min_re_w1,
    }


def write_map_data(path, m):
    """Write a GrowthMap as NPZ (all arrays) or CSV (the grid, plus `<stem>_dominant.csv`)."""
    if path.endswith(".npz"):
        write_npz(
            path,
            {
                "speeds_m_s": m.speeds,
                "wavelengths_m": m.wavelengths,
                "re_w1_W": m.re_w1,
                "min_re_w1_W": m.min_re_w1,
                "dominant_wavelength_m": m.dominant_wavelength,
                "dominant_frequency_hz": m.dominant_frequency,
            },
        )
        return [path]
    dominant = path[:-4] + "_dominant.csv"
    write_csv(path, map_columns(m))
    write_csv(dominant, dominant_columns(m))
    return [path, dominant]
