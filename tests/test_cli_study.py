"""`jaxcorr optimise --study FILE.toml` end to end on a small study: the optimised preset loads back with the
optimum, the variables table and the history are written; a bad study file exits 2 and writes nothing."""

import csv
import re

import pytest

import jaxcorr as jc
from jaxcorr.cli import main

STUDY = """
[base]
preset = "afferrante2009"
[base.set]
"contact.tractive_ratio" = 0.5

[conditions]
speeds_m_per_s = { lo = 20, hi = 50, n = 4 }
wavelengths_mm = { lo = 30, hi = 120, n = 46 }

[constraints]
min_tractive_ratio = 0.3

[optimiser]
method = "adam"
iterations = 50
learning_rate = 0.3

[[parameters]]
path = "contact.tractive_ratio"
lo = 0.1
hi = 0.6
transform = "linear"

[[parameters]]
path = "wheel.inertia"
lo = 10.0
hi = 40.0
"""


def read(path):
    with open(path) as fh:
        return list(csv.DictReader(fh))


def test_study_file_runs_and_writes_preset_table_history_and_figure(tmp_path, capsys):
    study = tmp_path / "study.toml"
    study.write_text(STUDY)
    out = tmp_path / "o"
    args = ["optimise", "--study", str(study), "--max-iter", "4", "--out", str(out / "best.toml")]
    args += ["--variables", str(out / "v.csv"), "--data", str(out / "h.csv"), "--plot", str(out / "h.png")]
    assert main(args) == 0
    text = capsys.readouterr().out
    assert "before" in text and "after" in text and "constraint traction" in text
    assert "4 iterations, 4 evaluations" in text  # --max-iter overrides the file's 50
    rows = read(out / "v.csv")
    assert [r["name"] for r in rows] == ["contact.tractive_ratio", "wheel.inertia"]
    assert [r["transform"] for r in rows] == ["linear", "log"]
    assert float(rows[0]["start"]) == pytest.approx(0.5)
    hist = read(out / "h.csv")
    assert len(hist) == 4
    assert float(hist[-1]["worst_growth_w"]) > float(hist[0]["worst_growth_w"])
    best = jc.load_preset(str(out / "best.toml"))
    for r in rows:
        assert float(jc.get(best, r["name"])) == pytest.approx(float(r["optimum"]), rel=1e-9)
    assert (out / "h.png").stat().st_size > 1000


@pytest.mark.parametrize(
    "text, extra, match",
    [
        ("", [], "is empty"),
        ("[base\n", [], "invalid TOML"),
        (STUDY.replace('"wheel.inertia"', '"wheel.inertai"'), [], r"parameters\[1\].*unknown parameter path"),
        (STUDY.replace("lo = 10.0", "lo = 50.0"), [], r"wheel.inertia.*LO < HI < inf, got 50:40"),
        (STUDY.replace('transform = "linear"', 'transform = "cubic"'), [], "transform = 'cubic'"),
        (
            STUDY.replace('transform = "linear"', 'transform = "log"').replace("lo = 0.1", "lo = 0.0"),
            [],
            "LO > 0",
        ),
        (STUDY, ["--vary", "wheel.inertia=10:40"], "--vary does not go with --study"),
        (STUDY, ["--variables", "v.txt"], r"--variables 'v.txt' must end in \.csv"),
    ],
)
def test_bad_study_exits_2_and_writes_nothing(tmp_path, monkeypatch, capsys, text, extra, match):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "s.toml").write_text(text)
    assert main(["optimise", "--study", "s.toml", *extra, "--out", "B.toml", "--data", "h.csv"]) == 2
    err = capsys.readouterr().err
    assert re.search(match, err), err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]


def test_optimise_needs_vary_or_study(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["optimise", "--out", "B.toml"]) == 2
    assert "--vary PATH=LO:HI (repeatable) or --study FILE.toml" in capsys.readouterr().err
    assert main(["optimise", "--vary", "wheel.inertia=10:40", "--variables", "v.csv", "--out", "B.toml"]) == 2
    assert "--variables is written by --study only" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_a_study_too_large_for_the_memory_is_refused_before_it_runs(tmp_path, monkeypatch, capsys):
    from jaxcorr.cli import resources

    monkeypatch.setattr(resources, "available_bytes", lambda: 1e9)
    monkeypatch.chdir(tmp_path)
    big = STUDY.replace("n = 4 }", "n = 30000 }").replace("n = 46 }", "n = 30000 }")
    (tmp_path / "s.toml").write_text(big)
    assert main(["optimise", "--study", "s.toml", "--out", "B.toml"]) == 2
    err = capsys.readouterr().err
    assert "optimise would need about" in err and "more than the 1 GB available" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]
