"""Edges of the command line: the resource guard (a command too large for the machine's memory is refused
at once, with its estimate and the memory available, and writes nothing; `--force` runs it), ranges that
start with a minus, one rule for missing output folders (created, parents included, by every command),
the defaults of `forecast`, the README's documentation commands, and the slow tests the summary names."""

import importlib
import os
import re
import shutil
import subprocess
import sys
import time

import numpy as np
import pytest

from jaxcorr import evolution as ev
from jaxcorr.cli import COMMANDS, main, parser, resources
from jaxcorr.cli.args import UsageError, check_out, check_out_folder
from jaxcorr.presets import load_preset

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HUGE_MAP = ["map", "--speeds", "10:60:100000", "--wavelengths", "0.02:0.2:100000"]


def run(capsys, argv):
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


# ---- the resource guard --------------------------------------------------------------------------


def test_available_memory_is_read_from_proc_meminfo():
    with open("/proc/meminfo", encoding="ascii") as fh:
        info = {line.split(":")[0]: int(line.split()[1]) * 1024 for line in fh}
    available = resources.available_bytes()
    assert 0 < available <= info["MemTotal"]
    assert abs(available - info["MemAvailable"]) < 0.25 * info["MemTotal"]  # it moves between the reads


def test_available_memory_falls_back_to_sysconf(monkeypatch):
    def no_proc(*args, **kwargs):
        raise OSError("no /proc")

    monkeypatch.setattr("builtins.open", no_proc)
    assert resources.available_bytes() == os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")


def test_oversized_map_is_refused_at_once_with_estimate_and_available(tmp_path, capsys):
    out = tmp_path / "new" / "m.png"
    t0 = time.perf_counter()
    code, stdout, err = run(capsys, [*HUGE_MAP, "--out", str(out), "--data", str(tmp_path / "m.csv")])
    elapsed = time.perf_counter() - t0
    assert code == 2 and stdout == "" and elapsed <= 1.0, (elapsed, err)
    assert err.count("\n") == 1 and err.startswith("jaxcorr: error: map would need about ")
    # the estimate: the 1e10-point map kept on the host, its figure and its CSV, terabytes
    estimate, _ = resources.map_estimate(100000, 100000, 2**20, True, "m.csv")
    assert f"about {resources.size(estimate)} of memory" in err and " TB of memory" in err
    assert re.search(r"more than the [\d.]+ [kMGT]B available \(MemAvailable\)", err)
    assert "--force" in err and "1e+10 points" in err
    assert os.listdir(tmp_path) == []


def test_refusal_names_the_memory_available(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(resources, "available_bytes", lambda: 16e9)
    code, _, err = run(capsys, [*HUGE_MAP, "--out", str(tmp_path / "m.png")])
    assert code == 2 and "more than the 16 GB available" in err
    assert os.listdir(tmp_path) == []


def test_a_normal_map_runs_and_force_runs_what_the_guard_refuses(tmp_path, capsys, monkeypatch):
    """The default map fits this machine; a small map on a machine of 1 MB is refused, and runs with
    --force into a folder that does not exist yet (created, parents included)."""
    default, _ = resources.map_estimate(101, 361, 2**20, False)
    assert default < resources.available_bytes()
    small = ["map", "--speeds", "10:60:4", "--wavelengths-mm", "20:200:7"]
    out, data = tmp_path / "a" / "b" / "m.png", tmp_path / "c" / "m.npz"
    monkeypatch.setattr(resources, "available_bytes", lambda: 1e6)
    code, _, err = run(capsys, [*small, "--out", str(out)])
    assert code == 2 and "more than the 1 MB available" in err and os.listdir(tmp_path) == []
    code, stdout, err = run(capsys, [*small, "--out", str(out), "--data", str(data), "--force"])
    assert code == 0, err
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and np.load(data)["re_w1_W"].shape == (4, 7)
    assert "4 x 7 map" in stdout


def test_chunk_size_bounds_the_evaluation_not_the_map_kept():
    """A chunked map evaluates one chunk of whole speeds at a time but keeps the whole grid for its figure
    (which needs more per point than the evaluation: the chunk size cannot rescue a map that does not
    fit); a sweep keeps one row per system, so there the chunk size is what bounds the evaluation."""
    points = 20000 * 361
    rows = 2**16 // 361  # the chunk: whole speeds of 361 points
    chunked, detail = resources.map_estimate(20000, 361, 2**16, True, "m.csv")
    whole, _ = resources.map_estimate(20000, 361, 2**24, False, "m.csv")
    output = (resources.FIGURE_POINT + resources.CSV_POINT) * points
    assert resources.FIGURE_POINT > resources.MAP_POINT
    assert chunked == pytest.approx(resources.START_BYTES + resources.HOST_POINT * points + output)
    assert whole == pytest.approx(resources.START_BYTES + output)
    assert f"{rows * 361:.4g} points at once" in detail and "7.22e+06 points" in detail
    s_small, _ = resources.sweep_estimate(10**6, 2, 11 * 91, 2**16, False)
    s_large, _ = resources.sweep_estimate(10**6, 2, 11 * 91, 2**24, False)
    assert s_large - s_small == pytest.approx(
        resources.SWEEP_POINT * 11 * 91 * ((2**24 // 1001) - (2**16 // 1001))
    )


GUARDED = [
    ["receptance", "--freq-hz", "20:3000:90000000", "--out", "OUT/h.png"],
    ["stability", "--speeds", "5:60:30000", "--tractive-ratios", "0.9:0.99:30000", "--out", "OUT/s.png"],
    ["forecast", "--years", "1000000", "--out", "OUT/f.png"],
    ["sweep", "--vary", "contact.tractive_ratio=0.1:0.6:100000", "--vary", "wheel.mass=300:400:10000"]
    + ["--data", "OUT/s.csv"],
    ["sensitivity", "--speeds", "10:60:30000", "--wavelengths-mm", "20:200:30000", "--out", "OUT/t.png"],
    ["optimise", "--vary", "contact.tractive_ratio=0.1:0.6", "--speeds", "10:60:30000"]
    + ["--wavelengths-mm", "20:200:30000", "--out", "OUT/b.toml"],
    ["simulate", "--travel-m", "50000", "--out", "OUT/sim.png"],
    ["map", "--speeds", "10:60:30000", "--wavelengths-mm", "20:200:30000", "--out", "OUT/m.png"],
]


@pytest.mark.parametrize("argv", GUARDED, ids=[a[0] for a in GUARDED])
def test_every_grid_command_is_guarded(tmp_path, capsys, monkeypatch, argv):
    """Refused in a second: before JAX is imported (main's guard), or for simulate, which needs its track,
    in its command before anything is computed (timed here once its modules are imported)."""
    monkeypatch.setattr(resources, "available_bytes", lambda: 1e9)
    importlib.import_module(f"jaxcorr.cli.{COMMANDS['simulate'][0]}")
    t0 = time.perf_counter()
    code, _, err = run(capsys, [a.replace("OUT", str(tmp_path)) for a in argv])
    assert code == 2 and f"{argv[0]} would need about" in err and "more than the 1 GB available" in err
    assert time.perf_counter() - t0 <= 1.0 and os.listdir(tmp_path) == []


def test_every_command_with_a_grid_has_force():
    sub = parser.build_parser()._subparsers._group_actions[0].choices
    for name in (
        "map",
        "receptance",
        "stability",
        "forecast",
        "sweep",
        "sensitivity",
        "optimise",
        "simulate",
    ):
        assert "--force" in sub[name].format_help(), name


# ---- ranges with a leading minus -----------------------------------------------------------------


@pytest.mark.parametrize("form", [["--speeds", "-10:60:11"], ["--speeds=-10:60:11"]], ids=["space", "equals"])
def test_negative_speed_parses_and_is_refused_by_its_check(tmp_path, capsys, form):
    code, _, err = run(capsys, ["map", *form, "--out", str(tmp_path / "m.png")])
    assert code == 2 and "expected one argument" not in err
    assert "--speeds = '-10:60:11': need 0 < LO < HI" in err and "got LO = -10" in err
    assert os.listdir(tmp_path) == []


def test_signed_values_parse():
    p = parser.build_parser()
    assert p.parse_args(["forecast", "--bands", "-5:16", "--out", "f.png"]).bands == "-5:16"
    a = p.parse_args(["sweep", "--vary", "contact.spin=-0.1:0.1:3", "--data", "s.csv"])
    assert a.vary == ["contact.spin=-0.1:0.1:3"]
    a = p.parse_args(
        ["sensitivity", "--positions", "-0.1,0.2", "--set", "contact.spin=-0.05", "--out", "t.png"]
    )
    assert a.positions == "-0.1,0.2" and a.set == ["contact.spin=-0.05"]
    assert p.parse_args(["simulate", "--speed", "-3", "--out", "x.png"]).speed == -3.0
    with pytest.raises(UsageError, match="unrecognized arguments: -x"):
        p.parse_args(["map", "--out", "m.png", "-x"])  # an option is still an option


# ---- one rule for output folders -----------------------------------------------------------------

# per command: an output in a folder that does not exist, then a bad value that the command checks after
# its outputs (so the refusal names that value, not the folder)
FOLDERS = {
    "map": (["map", "--out", "N/m.png", "--data", "N2/m.csv", "--chunk-points", "0"], "--chunk-points"),
    "receptance": (["receptance", "--out", "N/h.png", "--data", "N2/h.csv", "--preset", "nosuch"], "nosuch"),
    "stability": (["stability", "--out", "N/s.png", "--data", "N2/s.csv", "--preset", "nosuch"], "nosuch"),
    "forecast": (["forecast", "--out", "N/f.png", "--data", "N2/f.csv", "--preset", "nosuch"], "nosuch"),
    "reproduce": (["reproduce", "--out", "N/figs", "--preset", "nosuch"], "nosuch"),
    "simulate": (["simulate", "--out", "N/s.png", "--data", "N2/s.npz", "--preset", "nosuch"], "nosuch"),
    "sensitivity": (
        ["sensitivity", "--out", "N/t.png", "--data", "N2/t.csv", "--preset", "nosuch"],
        "nosuch",
    ),
    "optimise": (
        ["optimise", "--vary", "wheel.mass=300:400", "--out", "N/b.toml", "--data", "N2/h.csv"]
        + ["--plot", "N3/h.png", "--preset", "nosuch"],
        "nosuch",
    ),
    "sweep": (
        ["sweep", "--vary", "wheel.mass=300:400:3", "--data", "N/s.csv", "--out", "N2/s.png"]
        + ["--preset", "nosuch"],
        "nosuch",
    ),
    "validate": (["validate", "x2", "--out", "N/v"], "stopped here"),
}


def test_the_folder_cases_cover_every_command():
    assert set(FOLDERS) == set(COMMANDS)


@pytest.mark.parametrize("name", sorted(FOLDERS))
def test_every_command_accepts_a_missing_output_folder(tmp_path, capsys, monkeypatch, name):
    def stop(*args, **kwargs):
        raise ValueError("stopped here")

    monkeypatch.setattr("jaxcorr.cli.validate.run_study", stop)
    argv, needle = FOLDERS[name]
    base = str(tmp_path / "missing" / "parents")
    code, _, err = run(capsys, [re.sub(r"^N(\d?)/", base + r"\1/", a) for a in argv])
    assert code == 2 and needle in err and "does not exist" not in err, err
    if name != "validate":  # validate makes its folder before its first study; nothing else is written
        assert os.listdir(tmp_path) == []


def test_an_output_folder_under_a_file_is_refused(tmp_path):
    (tmp_path / "f").write_text("a file")
    with pytest.raises(UsageError, match="cannot create folder .* is a file"):
        check_out(str(tmp_path / "f" / "sub" / "m.png"), (".png",), "--out")
    with pytest.raises(UsageError, match="is a file"):
        check_out_folder(str(tmp_path / "f" / "sub"), "--out")


def test_receptance_creates_its_folders(tmp_path, capsys):
    out, data = tmp_path / "x" / "y" / "h.png", tmp_path / "z" / "h.csv"
    code, stdout, err = run(
        capsys, ["receptance", "--freq-hz", "20:3000:12", "--out", str(out), "--data", str(data)]
    )
    assert code == 0, err
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and len(data.read_text().splitlines()) == 13
    assert f"wrote {data}, {out}" in stdout


# ---- forecast defaults ---------------------------------------------------------------------------


def test_forecast_defaults_are_inside_the_track_models_validity():
    args = parser.build_parser().parse_args(["forecast", "--out", "f.png"])
    assert (args.years, args.preset, args.bands) == (10, "x2_uic60", "4:16")
    from jaxcorr.cli.forecast import parse_bands

    bands = parse_bands(args.bands)
    traffic, _ = ev.read_traffic(ev.example_traffic_path(), load_preset(args.preset))
    assert ev.validity_notes(traffic, ev.band_wavelengths(np.asarray(bands))) == [""] * len(bands)
    # the previous default (afferrante2009, the ISO 3095 bands) flags most of its bands
    old, _ = ev.read_traffic(ev.example_traffic_path(), load_preset("afferrante2009"))
    notes = ev.validity_notes(old, ev.band_wavelengths(np.arange(16, -6, -1)))
    assert "f<450Hz" in notes[6] and "lag" in notes[-1]


def test_forecast_runs_with_its_defaults_and_its_headline_has_no_warning(tmp_path, capsys):
    code, out, err = run(capsys, ["forecast", "--out", str(tmp_path / "f.png")])
    assert code == 0, err
    assert out.startswith("10-year forecast, 13 bands, 3 classes")
    headline = [line for line in out.splitlines() if line.startswith(("first to the threshold", "no band"))]
    assert len(headline) == 1 and "validity" not in headline[0]


def test_forecast_headline_says_when_its_band_is_outside_the_validity():
    from test_cli_report import small_forecast

    from jaxcorr.cli import report

    traffic = [type("C", (), {"name": "c", "passes_per_year": 1e5, "speeds": (20.0,), "spacings": None})]
    lines = report.forecast_report(small_forecast(np.array([0.5, -0.1])), traffic, ["f<450Hz", ""])
    assert lines[-1].endswith("; outside the model's validity there (f<450Hz, see the note column)")


# ---- the README's documentation commands ---------------------------------------------------------


def test_readme_docs_commands_run_from_a_fresh_checkout():
    with open(os.path.join(ROOT, "README.md"), encoding="utf-8") as fh:
        text = fh.read()
    blocks = re.findall(r"```bash\n(.*?)```", text, re.DOTALL)
    commands = [line for b in blocks for line in b.splitlines() if line and not line.startswith("#")]
    assert commands[0].startswith(
        "python3 -m venv .venv && .venv/bin/pip install -q . && .venv/bin/jaxcorr map"
    )
    docs = [c for c in commands if "[docs]" in c]
    assert docs and docs[0].startswith(
        "python3 -m venv .venv && .venv/bin/pip install -q '.[docs]' && .venv/bin/mkdocs build --strict"
    )
    for c in commands:  # every tool from the venv: no bare pip, mkdocs, jaxcorr or pytest
        for part in re.split(r"&&|;", c.split("#")[0]):
            assert part.split()[0] == "python3" or part.split()[0].startswith(".venv/bin/"), c


# ---- the summary names the slow tests left out ---------------------------------------------------


# the xdist case starts three processes that each import JAX (about a minute on a loaded 2-core machine)
@pytest.mark.parametrize(
    "workers", [[], pytest.param(["-n", "2"], marks=pytest.mark.slow)], ids=["one-process", "xdist"]
)
def test_summary_names_the_deselected_slow_tests(tmp_path, workers):
    shutil.copy(os.path.join(ROOT, "tests", "conftest.py"), tmp_path / "conftest.py")
    (tmp_path / "test_probe.py").write_text(
        "import pytest\n\n\ndef test_quick():\n    pass\n\n\n@pytest.mark.slow\ndef test_long():\n    pass\n"
    )
    (tmp_path / "pytest.ini").write_text("[pytest]\nmarkers =\n    slow: long\n")
    env = dict(os.environ, JAXCORR_TEST_XLA_DEFAULT="1", JAXCORR_NO_CACHE="1", PYTHONPATH=ROOT)
    plugins = [] if workers else ["-p", "no:xdist"]
    res = subprocess.run(
        [sys.executable, "-m", "pytest", "-m", "not slow", *plugins, *workers, "-p", "no:cacheprovider"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert res.returncode == 0, res.stdout + res.stderr
    assert "1 slow tests deselected (run `pytest -m slow`)" in res.stdout
    assert "test_probe.py::test_long" in res.stdout and "1 passed" in res.stdout
    assert "test_probe.py::test_quick" not in res.stdout.split("slow tests deselected")[1]
