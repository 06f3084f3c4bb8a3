"""``jaxcorr stability``: the figure, one CSV row per operating point with the library's numbers."""

import numpy as np

import jaxcorr as jc
from jaxcorr import cli, stability

SETS = [
    "model.friction_law=polach",
    "contact.friction_decay=3",
    "model.wheel_rotation=torsion",
    "wheel.axle_torsional_stiffness=4e6",
    "wheel.axle_torsional_damping=421.6",
]


def test_stability_writes_png_and_csv(tmp_path, capsys):
    png, csv = tmp_path / "s.png", tmp_path / "s.csv"
    argv = [
        "stability",
        "--preset",
        "afferrante2009",
        "--speeds",
        "10:40:4",
        "--tractive-ratios",
        "0.9:0.99:3",
    ]
    argv += ["--wavelengths-mm", "20:200:19", "--out", str(png), "--data", str(csv)]
    for s in SETS:
        argv += ["--set", s]
    assert cli.main(argv) == 0
    out = capsys.readouterr().out
    assert "self-excited" in out and "crosses zero" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rows = np.genfromtxt(csv, delimiter=",", names=True)
    assert rows.size == 4 * 3
    system = jc.replace(
        jc.load_preset("afferrante2009"),
        {
            "model.friction_law": "polach",
            "contact.friction_decay": 3.0,
            "model.wheel_rotation": "torsion",
            "wheel.axle_torsional_stiffness": 4e6,
            "wheel.axle_torsional_damping": 421.6,
        },
    )
    for r in rows:
        s = jc.replace(system, {"contact.tractive_ratio": float(r["tractive_ratio"])})
        np.testing.assert_allclose(
            r["stability_margin_per_s"], float(stability.margin(s, float(r["speed_m_per_s"]))), rtol=1e-8
        )
        assert r["stable"] == int(r["stability_margin_per_s"] > 0)
    assert np.any(rows["stable"] == 0) and np.any(rows["stable"] == 1)
    g = jc.growth_map(
        jc.replace(system, {"contact.tractive_ratio": 0.9}),
        np.linspace(10, 40, 4),
        np.linspace(20, 200, 19) * 1e-3,
    )
    np.testing.assert_allclose(rows["min_re_w1_W"][:4], np.asarray(g.min_re_w1), rtol=1e-8)


def test_crossings_interpolate_sign_changes():
    from jaxcorr.cli.stability import crossings

    assert crossings([0.0, 1.0, 2.0, 3.0], [1.0, -1.0, -3.0, 1.0]) == [0.5, 2.75]
    assert crossings([0.0, 1.0], [1.0, 2.0]) == []
