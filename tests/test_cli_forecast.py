"""The ``jaxcorr forecast`` command (kept apart from test_cli.py, which other work edits): outputs, their
agreement with the library, a measured-profile start, and usage errors before any output."""

import os

import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr import band_energy as be
from jaxcorr import cli
from jaxcorr import evolution as ev
from jaxcorr import roughness as ro
from jaxcorr.cli.parser import build_parser


def run(capsys, *argv):
    code = cli.main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_forecast_writes_figure_and_data(tmp_path, capsys):
    """x2_uic60 with the shipped 3-class mix, 3 years, from ISO 3095; a synthetic profile built from
    the ISO 3095 spectrum gives the same start."""
    png, csv, prof = tmp_path / "f.png", tmp_path / "f.csv", tmp_path / "p.csv"
    bands = list(range(12, 2, -1))
    x, z = ro.synthetic_profile(ro.iso3095_limit(bands), bands, 20.0, 1e-3, seed=2)
    np.savetxt(prof, np.column_stack([x, z]), delimiter=",", header="position_m,height_m", comments="")
    code, out, _ = run(
        capsys,
        "forecast",
        "--preset",
        "x2_uic60",
        "--years",
        "3",
        "--bands",
        "3:12",
        "--roughness",
        str(prof),
        "--out",
        str(png),
        "--data",
        str(csv),
    )
    assert code == 0, out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "first to the threshold" in out or "never reached" in out
    assert "X2 power bogie" in out and "threshold 50 um peak" in out
    d = np.genfromtxt(csv, delimiter=",", names=True)
    assert d.size == 10 and list(d["band"]) == bands
    # 3e-5 dB apart: the CLI removes the least-squares line of a measured profile (detrend="linear")
    np.testing.assert_allclose(d["level_db_year_0"], ro.iso3095_limit(bands), atol=1e-3)
    base = jc.load_preset("x2_uic60")
    traffic, law = ev.read_traffic(ev.example_traffic_path(), base)
    f = ev.forecast(traffic, bands, ro.iso3095_limit(bands), 3, law=law)
    np.testing.assert_allclose(d["level_db_year_3"], np.asarray(f.levels[3]), atol=1e-3)
    np.testing.assert_allclose(d["rate_db_per_year"], np.asarray(f.rate_db_per_year), rtol=1e-8)
    np.testing.assert_allclose(d["exponent_per_pass_x2_power_bogie"], np.asarray(f.exponents[0]), rtol=1e-8)
    np.testing.assert_allclose(
        d["gf_per_pass_freight_locomotive"], np.asarray(f.growth_rate_gf[2]), rtol=1e-8
    )
    assert not [p for p in os.listdir(tmp_path) if p.startswith(".jaxcorr-")]
    np.testing.assert_array_equal(d["passages"], 3 * float(f.passes_per_year))
    assert f"bands read by their energy: {be.DEFAULT_COMPONENTS} components each" in out
    sub = next(a for a in build_parser()._actions if getattr(a, "choices", None) and "forecast" in a.choices)
    help_text = " ".join(sub.choices["forecast"].format_help().split())
    assert f"{be.DEFAULT_COMPONENTS} narrow-band components" in help_text


def test_forecast_band_reading_flag(tmp_path, capsys):
    """--band-reading centre gives the library's centre reading; an unknown reading is a usage error."""
    png, csv = tmp_path / "f.png", tmp_path / "f.csv"
    argv = ["forecast", "--years", "2", "--bands", "6:8", "--out", str(png), "--data", str(csv)]
    code, out, _ = run(capsys, *argv, "--band-reading", "centre")
    assert code == 0 and "bands read at their centre wavelengths" in out
    d = np.genfromtxt(csv, delimiter=",", names=True)
    traffic, law = ev.read_traffic(ev.example_traffic_path(), jc.load_preset("x2_uic60"))
    bands = [8, 7, 6]
    f = ev.forecast(traffic, bands, ro.iso3095_limit(bands), 2, law=law, band_reading="centre")
    np.testing.assert_allclose(d["rate_db_per_year"], np.asarray(f.rate_db_per_year), rtol=1e-8)
    code, _, err = run(capsys, *argv[:-4], "--out", str(tmp_path / "g.png"), "--band-reading", "mean")
    assert code == 2 and "--band-reading" in err and not (tmp_path / "g.png").exists()


@pytest.mark.parametrize(
    "argv, match",
    [
        (["--years", "0"], "--years"),
        (["--years", "2", "--bands", "3-12"], "--bands"),
        (["--years", "2", "--traffic", "missing.toml"], "does not exist"),
        (["--years", "2", "--threshold-um", "-5"], "threshold"),
        (["--years", "2", "--bands=-8:0"], "ISO 3095"),
        (["--years", "2", "--set", "contact.tractive_ratio=2"], "tractive_ratio"),
    ],
)
def test_forecast_usage_errors(tmp_path, capsys, argv, match):
    out = tmp_path / "f.png"
    code, _, err = run(capsys, "forecast", *argv, "--out", str(out))
    assert code == 2 and match in err and err.count("\n") == 1
    assert not out.exists()
