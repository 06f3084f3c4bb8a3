"""Design studies from TOML (jaxcorr.design_toml): the shipped example is the 31-parameter study of
jaxcorr.design_study, and every bad entry is refused with its name, value and valid range."""

import copy
import os

import numpy as np
import pytest

from jaxcorr import design_study as ds
from jaxcorr import design_toml as dt
from jaxcorr.params import ParameterError

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLE = os.path.join(ROOT, "examples", "design_study.toml")

SMALL = {
    "base": {
        "preset": "afferrante2009",
        "set": {
            "contact": {"tractive_ratio": 0.5},
            "wheel": {"modal_frequencies_hz": [200.0], "modal_damping": [0.02], "modal_masses": [300.0]},
        },
    },
    "conditions": {
        "speeds_m_per_s": {"lo": 20, "hi": 50, "n": 4},
        "wavelengths_mm": [30, 60, 90, 120],
        "weights": [1, 2, 2, 1],
    },
    "constraints": {"min_tractive_ratio": 0.3, "min_stability_margin": 0.0, "stability_speeds_kmh": [72]},
    "optimiser": {"method": "lbfgs", "iterations": 7, "time_budget_s": 30},
    "parameters": [
        {"path": "contact.tractive_ratio", "lo": 0.1, "hi": 0.6, "transform": "linear"},
        {"path": "wheel.inertia", "lo": 10, "hi": 40},
    ],
}


def test_example_builds_the_study_of_make_study():
    spec = dt.load_study(EXAMPLE)
    assert spec.optimiser["method"] in ("adam", "lbfgs")
    study = dt.build(spec)
    ref = ds.make_study(stability_speeds=ds.conditions().speeds)
    assert [(v.name, v.lo, v.hi, v.log, v.unit) for v in study.variables] == [
        (v.name, v.lo, v.hi, v.log, v.unit) for v in ref.variables
    ]
    for key in ("speeds", "wavelengths", "weights", "positions"):
        np.testing.assert_array_equal(getattr(study.conditions, key), getattr(ref.conditions, key))
    assert study.constraint_names == ref.constraint_names == ("deflection", "stability_margin")
    np.testing.assert_array_equal(study.u0, ref.u0)
    assert study.base == ref.base
    value, g, violation = ds.loss(study, study.u0)
    assert (value, g, violation) == pytest.approx(ds.loss(ref, ref.u0), rel=1e-13, abs=0.0)
    assert g == pytest.approx(-ref.scale, rel=1e-13) and violation == 0.0


def test_small_study_reads_every_entry():
    spec = dt.study_from_dict(copy.deepcopy(SMALL))
    assert float(spec.base.contact.tractive_ratio) == 0.5  # the nested [base.set] table, flattened
    assert spec.base.wheel.modal_frequencies_hz == (200.0,)  # an array: a list-valued parameter
    np.testing.assert_allclose(spec.conditions.speeds, [20, 30, 40, 50])
    np.testing.assert_allclose(spec.conditions.wavelengths, [0.03, 0.06, 0.09, 0.12])
    np.testing.assert_allclose(spec.stability_speeds, [20.0])  # 72 km/h
    assert spec.deflection_limit is None and spec.min_tractive_ratio == 0.3
    assert spec.optimiser == {"method": "lbfgs", "iterations": 7, "time_budget_s": 30.0, "learning_rate": 0.1}
    tau, inertia = spec.variables
    assert not tau.log and inertia.log and inertia.unit == "kg m^2"


def _with(path, value):
    d = copy.deepcopy(SMALL)
    *keys, last = path
    table = d
    for k in keys:
        table = table[k]
    if value is KeyError:
        del table[last]
    else:
        table[last] = value
    return d


@pytest.mark.parametrize(
    "path, value, match",
    [
        (
            ("parameters", 0, "path"),
            "contact.tractive_rato",
            r"parameters\[0\].*unknown parameter path.*tractive_ratio",
        ),
        (("parameters", 0, "lo"), 0.7, r"parameters\[0\] \(contact.tractive_ratio\).*LO < HI.*0.7:0.6"),
        (("parameters", 0, "hi"), 1.5, r"contact.tractive_ratio = 1.5 is outside the valid range \[0, 1\)"),
        (("parameters", 0, "transform"), "cubic", r"transform = 'cubic' is not one of log, linear, box"),
        (
            ("parameters", 1, "hi"),
            KeyError,
            r"parameters\[1\] \(wheel.inertia\) hi = None must be a finite number",
        ),
        (("parameters", 1, "hi"), "40", r"hi = '40' must be a finite number"),
        (("parameters", 0, "index"), 1, r"index 1 does not match"),
        (("parameters", 0, "colour"), 1, r"parameters\[0\]: unknown key\(s\) colour"),
        (("parameters",), [], r"needs one or more \[\[parameters\]\]"),
        (("parameters", 1, "path"), "model.lag", r"model.lag.*cannot be varied"),
        (("parameters", 1), SMALL["parameters"][0], r"repeat contact.tractive_ratio"),
        (("base", "preset"), "nonesuch", r"\[base\].*nonesuch"),
        (("base", "set"), {"wheel.inertai": 3.0}, r"\[base\].*unknown parameter path 'wheel.inertai'"),
        (("base",), KeyError, r"needs a \[base\] table"),
        (("conditions", "speeds_kmh"), [30], r"exactly one of speeds_kmh, speeds_m_per_s"),
        (("conditions", "speeds_m_per_s"), KeyError, r"exactly one of .*got none"),
        (
            ("conditions", "wavelengths_mm"),
            [30, -5],
            r"wavelengths_mm\[1\] = -5 must be a finite number in \(0, inf\]",
        ),
        (("conditions", "weights"), [1, 2], r"weights has 2 values, need one per speed \(4\)"),
        (
            ("conditions", "speeds_m_per_s"),
            {"lo": 20, "hi": 10, "n": 4},
            r"speeds_m_per_s.hi = 10 must be .* \(20, inf\]",
        ),
        (
            ("conditions", "speeds_m_per_s"),
            {"lo": 20, "hi": 50, "n": 1},
            r"speeds_m_per_s.n = 1 must be an integer",
        ),
        (
            ("constraints", "max_deflection_mm"),
            -1.0,
            r"max_deflection_mm = -1.0 must be a finite number in \(0, 1000\]",
        ),
        (
            ("constraints", "min_tractive_ratio"),
            1.5,
            r"min_tractive_ratio = 1.5 must be a finite number in \(0, 1\]",
        ),
        (("constraints", "min_stability_margin"), KeyError, r"stability speeds need min_stability_margin"),
        (("optimiser", "method"), "bfgs", r"method = 'bfgs' is not one of lbfgs, adam"),
        (("optimiser", "iterations"), 0, r"iterations = 0 must be an integer in \[1, 100000\]"),
        (("optimiser", "time_budget_s"), 0, r"time_budget_s = 0 must be a finite number in \(0, 1e\+07\]"),
        (
            ("extra",),
            {},
            r"unknown key\(s\) extra; known: base, conditions, constraints, optimiser, parameters",
        ),
    ],
)
def test_bad_entries_are_refused_by_name_value_and_range(path, value, match):
    with pytest.raises(ParameterError, match=match):
        dt.study_from_dict(_with(path, value))


def test_log_transform_needs_a_positive_lower_bound():
    d = _with(("parameters", 0, "lo"), 0.0)
    d["parameters"][0]["transform"] = "log"
    d["parameters"][0]["path"] = "track.rail.loss_factor"
    d["base"]["preset"] = "metro_cologne_egg"
    d["base"]["set"] = {}
    with pytest.raises(ParameterError, match=r"log transform needs LO > 0, got LO = 0"):
        dt.study_from_dict(d)


def test_bad_files_are_refused(tmp_path):
    with pytest.raises(ParameterError, match="does not exist"):
        dt.load_study(tmp_path / "missing.toml")
    empty = tmp_path / "empty.toml"
    empty.write_text("\n  \n")
    with pytest.raises(ParameterError, match="is empty"):
        dt.load_study(empty)
    bad = tmp_path / "bad.toml"
    bad.write_text("[base\npreset = 1\n")
    with pytest.raises(ParameterError, match="invalid TOML"):
        dt.load_study(bad)
    comments = tmp_path / "comments.toml"
    comments.write_text("# nothing but a comment\n")
    with pytest.raises(ParameterError, match="empty study"):
        dt.load_study(comments)


def test_list_valued_parameters_take_an_index():
    d = copy.deepcopy(SMALL)
    d["parameters"].append({"path": "wheel.modal_frequencies_hz", "index": 0, "lo": 150.0, "hi": 250.0})
    spec = dt.study_from_dict(d)
    assert spec.variables[-1].name == "wheel.modal_frequencies_hz[0]" and spec.variables[-1].unit == "Hz"
    for index, match in ((None, r"is a list; give index = 0..0"), (3, r"index 3 outside 0..0")):
        d["parameters"][-1]["index"] = index
        if index is None:
            del d["parameters"][-1]["index"]
        with pytest.raises(ParameterError, match=match):
            dt.study_from_dict(d)
