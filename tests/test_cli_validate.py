"""``jaxcorr validate``: the files every study writes, their columns, and its usage errors. The studies'
physics is tested in their own modules; here a small Study built by hand goes through the writer."""

import csv

import numpy as np
import pytest

from jaxcorr import cli
from jaxcorr.cli.validate import band_columns, write_study
from jaxcorr.roughness import band_wavelengths
from jaxcorr.validation import STUDIES, Ablation, BandLevels, Statement, Study, run_study


def small_study(years=3):
    bands = np.arange(-2, 3)
    lam = np.asarray(band_wavelengths(bands))
    levels = np.linspace(0.0, 1.0, years + 1)[:, None] + np.arange(5.0)[None, :]
    spectra = tuple(
        BandLevels(model, rail, bands, lam, levels + k, np.full(5, 1e-6 * (k + 1)))
        for k, (model, rail) in enumerate(
            [("linear", "inner"), ("linear", "outer"), ("time_domain", "inner")]
        )
    )
    return Study(
        name="demo",
        title="a hand-made study",
        spectra=spectra,
        statements=(
            Statement("it grows at 40 mm", "yes", "1e-6 per pass", True),
            Statement("x", "1", "2", None),
        ),
        key_wavelengths=lam[1:3],
        ablations=(
            Ablation("the study", np.array([1e-6, 2e-6])),
            Ablation("spin off", np.array([3e-7, -1e-7])),
        ),
        marks=((0.03, 0.07, "grows"),),
    )


def read(path):
    with open(path, encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def test_write_study_columns_and_values(tmp_path):
    study = small_study()
    written = write_study(study, str(tmp_path))
    assert sorted(p.rsplit("/", 1)[-1] for p in written) == [
        "demo_ablations.csv",
        "demo_bands.csv",
        "demo_comparison.csv",
        "demo_spectra.png",
    ]
    rows = read(tmp_path / "demo_bands.csv")
    assert list(rows[0]) == ["model", "rail", "band", "wavelength_mm"] + [f"year_{y}" for y in range(4)] + [
        "growth_per_pass"
    ]
    assert len(rows) == 15
    third = [r for r in rows if r["model"] == "time_domain"]
    assert [int(r["band"]) for r in third] == list(range(-2, 3))
    np.testing.assert_allclose([float(r["wavelength_mm"]) for r in third], 1e3 * study.spectra[2].wavelengths)
    np.testing.assert_allclose([float(r["year_3"]) for r in third], study.spectra[2].levels[3])
    np.testing.assert_allclose(float(third[0]["growth_per_pass"]), 3e-6)
    comparison = read(tmp_path / "demo_comparison.csv")
    assert [r["reproduced"] for r in comparison] == ["yes", "not comparable"]
    ablations = read(tmp_path / "demo_ablations.csv")
    key = [c for c in ablations[0] if c.startswith("growth_per_pass_")]
    assert len(key) == 2 and float(ablations[1][key[1]]) == pytest.approx(-1e-7)
    assert (tmp_path / "demo_spectra.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_spectra_of_different_lengths_are_refused():
    study = small_study()
    short = study.spectra[0]._replace(levels=study.spectra[0].levels[:2])
    with pytest.raises(ValueError, match="different numbers of years"):
        band_columns(study._replace(spectra=(short,) + study.spectra[1:]))


def test_unknown_study(tmp_path, capsys):
    assert cli.main(["validate", "nowhere", "--out", str(tmp_path)]) == 2
    assert "invalid choice: 'nowhere'" in capsys.readouterr().err
    with pytest.raises(ValueError, match="study = 'nowhere'"):
        run_study("nowhere")
    assert STUDIES == ("x2", "cologne")


def test_out_must_be_a_folder(tmp_path, capsys):
    target = tmp_path / "file.txt"
    target.write_text("")
    assert cli.main(["validate", "x2", "--out", str(target)]) == 2
    assert "exists and is not a folder" in capsys.readouterr().err
