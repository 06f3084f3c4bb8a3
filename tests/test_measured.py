import dataclasses

import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr.receptances.measured_data import read_csv


def _write(path, f, h, header=True):
    with open(path, "w") as fh:
        if header:
            fh.write("frequency_hz,re_m_per_N,im_m_per_N\n")
        for a, b in zip(f, h, strict=False):
            fh.write(f"{float(a)!r},{float(b.real)!r},{float(b.imag)!r}\n")


@pytest.fixture
def measured_system(tmp_path):
    """A 'measurement' made from the X2 discrete model at 200 log-spaced frequencies."""
    x2 = jc.load_preset("x2_uic60")
    f = np.geomspace(40.0, 3000.0, 200)
    h = np.asarray(jc.receptance(x2.track, 2 * np.pi * f))
    _write(tmp_path / "H.csv", f, h)
    text = jc.preset_toml(x2, "m").replace('model = "discrete"', 'model = "measured"\nfile = "H.csv"')
    # the discrete track's own keys (its supports), which a measured track does not have
    support_keys = {f.name for f in dataclasses.fields(jc.DiscreteTrack)} - {
        f.name for f in dataclasses.fields(jc.MeasuredTrack)
    }
    lines = [ln for ln in text.splitlines() if ln.split(" = ")[0] not in support_keys]
    (tmp_path / "m.toml").write_text("\n".join(lines))
    return x2, jc.load_preset(str(tmp_path / "m.toml"))


def test_interpolation_reproduces_the_model_between_samples(measured_system):
    x2, m = measured_system
    f = np.geomspace(45.0, 2900.0, 3001)  # between the samples
    exact = np.asarray(jc.receptance(x2.track, 2 * np.pi * f))
    approx = np.asarray(jc.receptance(m.track, 2 * np.pi * f))
    err = np.abs(approx / exact - 1)
    # 200 samples over two decades (2 % apart) under-resolve the sharp pinned-pinned anti-resonance
    # above a sleeper, where |H| is small: bound the error against the receptance's scale there
    scale = np.max(np.abs(exact))
    assert np.max(np.abs(approx - exact)) < 0.01 * scale
    assert np.median(err) < 1e-4
    # exact at the samples
    f_s = np.asarray(m.track.frequencies_hz)
    np.testing.assert_allclose(
        jc.receptance(m.track, 2 * np.pi * f_s),
        np.asarray(m.track.real_part) + 1j * np.asarray(m.track.imag_part),
        rtol=1e-12,
    )


def test_measured_track_in_maps_and_range_errors(measured_system):
    x2, m = measured_system
    speeds, waves = np.linspace(10, 60, 6), np.linspace(0.03, 0.2, 41)
    mm = jc.growth_map(m, speeds, waves)
    ref = jc.growth_map(x2, speeds, waves)
    np.testing.assert_allclose(mm.dominant_frequency, ref.dominant_frequency, rtol=0.02)
    with pytest.raises(ValueError, match="outside the measured receptance range"):
        jc.growth_map(m, speeds, np.linspace(0.002, 0.2, 41))
    with pytest.raises(ValueError, match="outside the measured"):
        jc.w1(m, 1.0, 0.2)  # 5 Hz


def test_malformed_files(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_text("f,re,im\n1,2\n")
    with pytest.raises(ValueError, match="columns"):
        read_csv(p)
    p.write_text("f,re,im\n10,1,1\n5,1,1\n20,1,1\n30,1,1\n")
    with pytest.raises(ValueError, match="increasing"):
        read_csv(p)
    p.write_text("f,re,im\n10,1,1\nx,1,1\n")
    with pytest.raises(ValueError, match="not three numbers"):
        read_csv(p)
    p.write_text("f,re,im\n10,1,1\n")
    with pytest.raises(ValueError, match="at least 4"):
        read_csv(p)
    with pytest.raises(ValueError, match="cannot read"):
        read_csv(tmp_path / "missing.csv")
