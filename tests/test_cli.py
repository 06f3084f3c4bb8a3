import os

import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr import cli
from jaxcorr import reproduce as rp


def run(capsys, *argv):
    code = cli.main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_map_writes_png_and_csv(tmp_path, capsys):
    png, csv = tmp_path / "m.png", tmp_path / "m.csv"
    code, out, _ = run(
        capsys,
        "map",
        "--preset",
        "afferrante2009",
        "--speeds",
        "10:60:6",
        "--wavelengths-mm",
        "20:200:91",
        "--out",
        str(png),
        "--data",
        str(csv),
    )
    assert code == 0 and "f* =" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    grid = np.genfromtxt(csv, delimiter=",", names=True)
    assert grid.size == 6 * 91 and set(grid.dtype.names) >= {"speed_m_s", "wavelength_m", "re_w1_W"}
    dom = np.genfromtxt(tmp_path / "m_dominant.csv", delimiter=",", names=True)
    m = jc.growth_map(
        jc.load_preset("afferrante2009"), np.linspace(10, 60, 6), np.linspace(20, 200, 91) * 1e-3
    )
    np.testing.assert_allclose(dom["dominant_frequency_hz"], m.dominant_frequency, rtol=1e-8)
    assert not [p for p in os.listdir(tmp_path) if p.startswith(".jaxcorr-")]


def test_map_npz_and_set(tmp_path, capsys):
    npz = tmp_path / "m.npz"
    code, _, _ = run(
        capsys,
        "map",
        "--set",
        "contact.tractive_ratio=0.5",
        "--set",
        "wheel.inertia=inf",
        "--set",
        "model.lag=none",
        "--speeds",
        "20:40:3",
        "--wavelengths-mm",
        "20:100:41",
        "--out",
        str(tmp_path / "m.svg"),
        "--data",
        str(npz),
    )
    assert code == 0
    d = np.load(npz)
    s = jc.load_preset(
        "afferrante2009",
        overrides={"contact.tractive_ratio": 0.5, "wheel.inertia": float("inf"), "model.lag": "none"},
    )
    np.testing.assert_allclose(
        d["re_w1_W"], jc.growth_map(s, np.linspace(20, 40, 3), np.linspace(20, 100, 41) * 1e-3).re_w1
    )


def test_preset_file_round_trip(tmp_path, capsys):
    s = jc.load_preset("afferrante2009", overrides={"contact.d_over_a": 9.0})
    path = tmp_path / "mine.toml"
    path.write_text(jc.preset_toml(s, "mine"))
    code, _, _ = run(
        capsys,
        "map",
        "--preset",
        str(path),
        "--speeds",
        "10:20:3",
        "--wavelengths-mm",
        "20:60:5",
        "--out",
        str(tmp_path / "x.png"),
    )
    assert code == 0


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["map", "--out", "OUT/x.png", "--set", "contact.tractive_ratio=1.2"], "contact.tractive_ratio"),
        (["map", "--out", "OUT/x.png", "--set", "contact.tractve_ratio=0.2"], "close names"),
        (["map", "--out", "OUT/x.png", "--set", "model.lag=front"], "model.lag"),
        (["map", "--out", "OUT/x.png", "--set", "wheel.mass"], "PATH=VALUE"),
        (["map", "--out", "OUT/x.txt"], ".png"),
        (["map", "--out", "OUT/x.png", "--data", "OUT/x.json"], ".csv"),
        # a missing output folder is made when the first file is written: nothing made before then
        (["map", "--out", "OUT/nowhere/x.png", "--chunk-points", "0"], "--chunk-points"),
        (["map", "--out", "OUT/x.png", "--speeds", "60:10:5"], "LO < HI"),
        (["map", "--out", "OUT/x.png", "--wavelengths-mm", "a:b:c"], "LO:HI:N"),
        (["map", "--out", "OUT/x.png", "--preset", "nosuch"], "unknown preset"),
        (["map"], "--out"),
        (["frobnicate"], "invalid choice"),
        (["reproduce", "--out", "OUT/a/b", "--preset", "nosuch"], "unknown preset"),
    ],
)
def test_usage_errors_exit_2_one_line_nothing_written(tmp_path, capsys, argv, needle):
    argv = [a.replace("OUT", str(tmp_path)) for a in argv]
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("jaxcorr: error:") and needle in err
    assert os.listdir(tmp_path) == []


# the paper's 51 x 361 grid is the slow case; the default run maps every figure on an 11 x 91 grid with
# the same axes (every speed of Fig 5 on it), which checks the same files and the same Fig 4 band
@pytest.mark.parametrize("full_grid", [False, pytest.param(True, marks=pytest.mark.slow)])
def test_reproduce_writes_every_figure(tmp_path, capsys, monkeypatch, full_grid):
    if not full_grid:
        monkeypatch.setattr(rp, "SPEEDS", np.linspace(rp.SPEEDS[0], rp.SPEEDS[-1], 11))
        monkeypatch.setattr(rp, "WAVELENGTHS", np.linspace(rp.WAVELENGTHS[0], rp.WAVELENGTHS[-1], 91))
    code, out, _ = run(capsys, "reproduce", "--out", str(tmp_path / "figs"))
    assert code == 0 and "Figs 8-10 need a discretely supported track" in out
    names = sorted(os.listdir(tmp_path / "figs"))
    for k in (3, 4, 6, 7, 8, 9, 10):
        assert f"fig{k}.png" in names and f"fig{k}.csv" in names
    assert {"fig5.png", "fig5a.csv", "fig5b.csv"} <= set(names)
    fig4 = np.genfromtxt(tmp_path / "figs" / "fig4.csv", delimiter=",", names=True)
    f = fig4["dominant_frequency_hz_d3"]
    assert np.all((f > 300) & (f < 600))


def test_receptance_command(tmp_path, capsys):
    png, csv = tmp_path / "h.png", tmp_path / "h.csv"
    code, out, _ = run(
        capsys,
        "receptance",
        "--preset",
        "x2_uic60",
        "--freq-hz",
        "50:2000:200",
        "--out",
        str(png),
        "--data",
        str(csv),
    )
    assert code == 0 and "mid-span" in out
    d = np.genfromtxt(csv, delimiter=",", names=True)
    assert (
        d.size == 200
        and d["frequency_hz"][0] == pytest.approx(50)
        and d["frequency_hz"][-1] == pytest.approx(2000)
    )
    s = jc.load_preset("x2_uic60")
    h = complex(jc.receptance(s.track, 2 * np.pi * 50.0))
    assert d["re_h_above_a_sleeper_m_per_N"][0] == pytest.approx(h.real, rel=1e-8)
    code, _, err = run(
        capsys,
        "receptance",
        "--preset",
        "x2_uic60",
        "--set",
        "track.position=0.7",
        "--out",
        str(tmp_path / "bad.png"),
    )
    assert code == 2 and "track.position" in err and not (tmp_path / "bad.png").exists()
