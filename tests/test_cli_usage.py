"""Every command rejects a bad argument the same way: exit code 2, one line on stderr starting
``jaxcorr: error:`` and naming the problem, no traceback, nothing written."""

import os

import pytest

from jaxcorr.cli import main

FIG = "OUT/x.png"
VARY = ["--vary", "contact.tractive_ratio=0.1:0.6"]
CASES = [
    # map and receptance
    (["map", "--out", FIG, "--chunk-points", "0"], "--chunk-points"),
    (["map", "--out", FIG, "--devices", "0"], "--devices"),
    (["map", "--out", FIG, "--speeds", "10:60"], "LO:HI:N"),
    (["map", "--out", "OUT"], ".png"),
    (["receptance", "--out", FIG, "--freq-hz", "3000:20:10"], "LO < HI"),
    (["receptance", "--out", FIG, "--data", "OUT/h.npz"], ".csv"),
    (["receptance", "--out", "OUT/h.jpg"], ".png"),
    # stability
    (["stability", "--out", FIG, "--tractive-ratios", "0.9:1.2:4"], "below 1"),
    (["stability", "--out", FIG, "--speeds", "60:10:4"], "LO < HI"),
    (["stability", "--out", FIG, "--data", "OUT/s.npz"], ".csv"),
    (["stability", "--out", FIG, "--set", "model.friction_law=stribeck"], "model.friction_law"),
    (["stability", "--out", FIG, "--set", "wheel.inertia=inf"], "wheel.inertia"),
    (["stability", "--out", FIG, "--set", "model.wheel_rotation=torsion"], "axle_torsional_stiffness"),
    (["stability", "--out", "OUT/s.txt"], ".png"),
    # forecast
    (["forecast", "--years", "x", "--out", FIG], "--years"),
    (["forecast", "--years", "2", "--roughness", "OUT/none.csv", "--out", FIG], "does not exist"),
    (["forecast", "--years", "2", "--out", FIG, "--data", "OUT/f.npz"], ".csv"),
    # reproduce
    (["reproduce", "--out", "OUT/figs", "--set", "model.lag=front"], "model.lag"),
    (["reproduce", "--out", "OUT/figs", "--preset", "nosuch"], "unknown preset"),
    (["reproduce"], "--out"),
    # simulate
    (["simulate", "--out", FIG, "--travel-m", "-1"], "--travel-m"),
    (["simulate", "--out", FIG, "--iterations", "0"], "--iterations"),
    (["simulate", "--out", FIG, "--creep-law", "coulomb"], "invalid choice"),
    (["simulate", "--validate", "--freq-hz", "1500:300:3"], "LO < HI"),
    # sensitivity
    (["sensitivity", "--out", "OUT/bad.txt"], ".png"),
    (["sensitivity", "--out", FIG, "--top", "0"], "--top"),
    (["sensitivity", "--out", FIG, "--data", "OUT/s.json"], ".csv"),
    (["sensitivity", "--out", FIG, "--wavelengths-mm", "200:20:5"], "LO < HI"),
    (["sensitivity", "--out", FIG, "--weights", "1,x"], "--weights"),
    # optimise
    (["optimise", *VARY, "--out", "OUT/b.toml", "--learning-rate", "-1"], "--learning-rate"),
    (["optimise", *VARY, "--out", "OUT/b.toml", "--starts", "0"], "--starts"),
    (["optimise", *VARY, "--out", "OUT/b.toml", "--plot", "OUT/p.txt"], "--plot"),
    (["optimise", *VARY, "--out", "OUT/b.toml", "--soft", "0"], "--soft"),
    (["optimise", *VARY, "--out", "OUT/b.toml", "--max-deflection-mm", "-2"], "--max-deflection-mm"),
    (["optimise", *VARY, "--out", "OUT/b.toml", "--constraint", "wheel.mass>=heavy"], "bad value"),
    (["optimise", *VARY, "--out", "OUT/b.toml", "--constraint", "wheel.mas>=300"], "wheel.mas"),
    (["optimise", *VARY, "--out", "OUT/b.toml", "--also-preset", "nosuch"], "unknown preset"),
    (["optimise", "--vary", "contact.tractive_ratio", "--out", "OUT/b.toml"], "PATH=LO:HI"),
    # sweep
    (["sweep", "--vary", "contact.tractive_ratio=0.2:0.6:1", "--data", "OUT/s.csv"], "N must be"),
    (["sweep", "--vary", "contact.tractive_ratio=0.2:0.6", "--data", "OUT/s.csv"], "LO:HI:N"),
    (
        [
            "sweep",
            "--vary",
            "contact.tractive_ratio=0.2:0.6:3",
            "--vary",
            "wheel.mass=300:400:2",
            "--vary",
            "wheel.inertia=10:30:2",
            "--data",
            "OUT/s.csv",
            "--out",
            FIG,
        ],
        "one or two",
    ),
    (
        ["sweep", "--vary", "contact.tractive_ratio=0.2:0.6:3", "--data", "OUT/s.csv", "--chunk-points", "0"],
        "--chunk-points",
    ),
    (["sweep", "--vary", "contact.tractive_ratio=0.2:0.6:3"], "--data"),
]


@pytest.mark.parametrize("argv, needle", CASES, ids=[" ".join(a[:1] + a[-2:]) for a, _ in CASES])
def test_bad_argument_exits_2_with_one_line_and_writes_nothing(tmp_path, capsys, argv, needle):
    code = main([a.replace("OUT", str(tmp_path)) for a in argv])
    out, err = capsys.readouterr()
    assert code == 2, out
    assert err.count("\n") == 1 and err.startswith("jaxcorr: error:") and needle in err
    assert "Traceback" not in err
    assert os.listdir(tmp_path) == []


def test_reproduce_out_must_be_a_folder(tmp_path, capsys):
    f = tmp_path / "figs"
    f.write_text("not a folder")
    assert main(["reproduce", "--out", str(f)]) == 2
    assert "is not a folder" in capsys.readouterr().err
    assert os.listdir(tmp_path) == ["figs"] and f.read_text() == "not a folder"
