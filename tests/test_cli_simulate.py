"""The ``jaxcorr simulate`` command: a pass with wear iterations, the validation table, usage errors."""

import os

import numpy as np
import pytest

from jaxcorr.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_simulate_writes_figure_and_data(tmp_path, capsys):
    png, npz = tmp_path / "sim.png", tmp_path / "sim.npz"
    rough = tmp_path / "r.csv"
    x = np.linspace(0, 2.0, 2001)
    np.savetxt(
        rough,
        np.column_stack([x, 2e-7 * np.sin(2 * np.pi * x / 0.031)]),
        delimiter=",",
        header="x_m,height_m",
        comments="",
    )
    code, out, err = run(
        capsys,
        "simulate",
        "--travel-m",
        "1.2",
        "--ripple-mm",
        "60:0.001",
        "--roughness",
        str(rough),
        "--passes",
        "1e5",
        "--iterations",
        "2",
        "--out",
        str(png),
        "--data",
        str(npz),
    )
    assert code == 0, err
    assert "wear iteration 2/2" in out and "rail modes" in out
    d = np.load(npz)
    assert d["normal_force"].size == d["x_m"].size and d["profile_final_m"].size == d["profile_x_m"].size
    assert np.all(d["normal_force"] > 0)
    lam = d["normal_force_spectrum_wavelength_m"]
    assert lam[np.argmax(d["normal_force_spectrum_amplitude"] * (lam < 0.3))] == pytest.approx(0.06, rel=0.1)
    assert png.exists()


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["simulate"], "--out is required"),
        (["simulate", "--out", "OUT/x.txt"], ".png"),
        (["simulate", "--out", "OUT/x.png", "--ripple-mm", "50"], "WAVELENGTH:AMPLITUDE"),
        (["simulate", "--out", "OUT/x.png", "--ripple-mm", "5:10"], "AMPLITUDE < WAVELENGTH"),
        (["simulate", "--out", "OUT/x.png", "--speed", "-3"], "--speed > 0"),
        (["simulate", "--out", "OUT/x.png", "--roughness", "OUT/none.csv"], "cannot read rail profile"),
        (["simulate", "--out", "OUT/x.png", "--preset", "afferrante2009"], "supported track"),
        (["simulate", "--out", "OUT/x.png", "--set", "track.pad_loss_factor=0.2"], "pad_loss_factor"),
        (["simulate", "--validate", "--data", "OUT/t.npz"], ".csv"),
    ],
)
def test_simulate_usage_errors(tmp_path, capsys, argv, needle):
    argv = [a.replace("OUT", str(tmp_path)) for a in argv]
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("jaxcorr: error:") and needle in err
    assert os.listdir(tmp_path) == []


def test_simulate_roughness_must_cover_the_pass(tmp_path, capsys):
    rough = tmp_path / "r.csv"
    np.savetxt(rough, np.column_stack([np.linspace(0, 0.5, 11), np.zeros(11)]), delimiter=",")
    code, _, err = run(
        capsys, "simulate", "--travel-m", "1.4", "--roughness", str(rough), "--out", str(tmp_path / "x.png")
    )
    assert code == 2 and "covers" in err and not (tmp_path / "x.png").exists()


@pytest.mark.slow
def test_simulate_validate_prints_the_table(tmp_path, capsys):
    csv = tmp_path / "v.csv"
    code, out, err = run(capsys, "simulate", "--validate", "--freq-hz", "300:1500:3", "--data", str(csv))
    assert code == 0, err
    assert "smeared" in out and "loss of contact" in out
    d = np.genfromtxt(csv, delimiter=",", names=True)
    for key in ("p1", "q1", "omega1", "w1"):
        assert np.all(np.abs(d[f"{key}_magnitude_error"]) < 0.03)
        assert np.all(np.abs(d[f"{key}_phase_error_deg"]) < 3.0)


def test_simulate_several_wheels(tmp_path, capsys):
    """--wheel-offsets: a record per wheel, the wear summed along the rail, usage errors before work."""
    npz = tmp_path / "sim.npz"
    code, out, err = run(
        capsys,
        "simulate",
        "--travel-m",
        "1.2",
        "--ripple-mm",
        "60:0.001",
        "--wheel-offsets",
        "0,0.4",
        "--passes",
        "1e5",
        "--out",
        str(tmp_path / "s.png"),
        "--data",
        str(npz),
    )
    assert code == 0, err
    assert "2 wheels at 0, 0.4 m" in out and "wear iteration 1/1" in out
    d = np.load(npz)
    assert d["normal_force"].shape == (d["x_m"].size, 2) and np.all(d["normal_force"] > 0)
    np.testing.assert_array_equal(d["wheel_offsets_m"], [0.0, 0.4])
    assert d["rail_wear_depth_per_passage_m"].shape == d["profile_x_m"].shape
    assert d["normal_force_spectrum_amplitude"].shape == (d["normal_force_spectrum_wavelength_m"].size, 2)
    for offsets, needle in (
        ("0.5,1", "must start at 0"),
        ("0,x", "--wheel-offsets"),
        ("0,1.0", "must exceed the wheel spacing"),
    ):
        (tmp_path / "bad").mkdir(exist_ok=True)
        code, _, err = run(
            capsys,
            "simulate",
            "--travel-m",
            "1.2",
            "--wheel-offsets",
            offsets,
            "--out",
            str(tmp_path / "bad" / "x.png"),
        )
        assert code == 2 and needle in err and err.count("\n") == 1
        assert os.listdir(tmp_path / "bad") == []


def test_simulate_fastsim_writes_the_lateral_profile(tmp_path, capsys):
    """--creep-law fastsim: the strips across the rail, their wear per passage along the rail, and the
    rail's lateral profile after the passages, whose width mean is the worn depth of the scalar path."""
    npz = tmp_path / "sim.npz"
    code, out, err = run(
        capsys,
        "simulate",
        "--creep-law",
        "fastsim",
        "--travel-m",
        "0.3",
        "--ripple-mm",
        "40:0.002",
        "--passes",
        "1e5",
        "--out",
        str(tmp_path / "s.png"),
        "--data",
        str(npz),
    )
    assert code == 0, err
    d = np.load(npz)
    ny = d["strip_y_m"].size
    assert d["strip_work"].shape == (d["x_m"].size, ny)
    assert d["lateral_wear_depth_per_passage_m"].shape == (d["profile_x_m"].size, ny)
    lateral = d["lateral_profile_final_m"]
    assert lateral.shape == (d["profile_x_m"].size, ny) and lateral.max() <= 0.0 and lateral.min() < 0.0
    # symmetric across the rail without lateral creepage or spin
    np.testing.assert_allclose(lateral, lateral[:, ::-1], rtol=1e-9, atol=1e-9 * abs(lateral.min()))


@pytest.mark.slow
def test_simulate_validate_fastsim(tmp_path, capsys):
    csv = tmp_path / "v.csv"
    code, out, err = run(
        capsys,
        "simulate",
        "--validate",
        "--creep-law",
        "fastsim",
        "--freq-hz",
        "300:1500:3",
        "--data",
        str(csv),
    )
    assert code == 0, err
    assert "fastsim" in out
    d = np.genfromtxt(csv, delimiter=",", names=True)
    for key in ("p1", "q1", "omega1", "w1"):
        assert np.all(np.abs(d[f"{key}_patch_magnitude_error"]) < 0.03)
        assert np.all(np.abs(d[f"{key}_patch_phase_error_deg"]) < 3.0)
