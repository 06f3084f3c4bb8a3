"""The Cologne Egg field study: the preset against the paper's tables, the modes, the per-rail contact from
the steady-curving model, and the study's output (Z. Wang, Z. Lei, Y. Zhao, Y. Xu (2020), "Rail
corrugation characteristics of Cologne Egg fastener section in small radius curve", Shock and
Vibration)."""

import csv
import math

import jax
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr.contact import geometry
from jaxcorr.curving import bogie_curving
from jaxcorr.curving_cases import CANT_BASE, METRO_CANT, METRO_RADIUS, METRO_SPEED, metro_bogie
from jaxcorr.validation import cologne as cg
from jaxcorr.validation import cologne_case as cc

jax.config.update("jax_enable_x64", True)

PRESET = jc.load_preset("metro_cologne_egg")


def test_preset_values_are_tables_2_and_3():
    s = PRESET
    t, r, w, c = s.track, s.track.rail, s.wheel, s.contact
    # Table 3
    assert float(t.pad_stiffness) == 12.07e6 and float(t.pad_damping) == 1361.12
    assert float(t.spacing) == 0.6
    assert float(t.ballast_stiffness) == 1.7e8 and float(t.ballast_damping) == 3.1e4
    assert float(r.youngs_modulus) == 2.059e11 and float(r.poisson_ratio) == 0.3
    assert float(r.mass_per_length) == pytest.approx(7800 * float(r.area), rel=1e-3)
    assert float(c.friction) == 0.35
    # the slab of Sec 5.3 (2700 mm x 300 mm) at the Table 3 density, half per rail, over one fastener bay
    assert float(t.sleeper_mass) == pytest.approx(2400 * 1.35 * 0.3 * 0.6, rel=1e-12)
    # Table 2
    assert float(w.mass) == 1420 / 2
    assert float(w.suspension_stiffness) == 1.3e6 and float(w.suspension_damping) == 2400
    assert float(w.sprung_mass) == 4420 / 4
    assert float(w.radius) == 0.84 / 2  # Sec 5.3
    # Table 2 masses over the 8 wheels of a car
    assert float(c.normal_load) == pytest.approx((26040 + 2 * 4420 + 4 * 1420) * 9.81 / 8, rel=2e-3)
    # Sec 5.3, Fig 16
    np.testing.assert_array_equal(np.asarray(w.modal_frequencies_hz), cg.PAPER_MODES)


def test_modes_are_peaks_of_the_wheel_receptance():
    """The modes of Fig 16 are the peaks of the preset's wheel receptance within 0.2 %; on the track the
    coupled wheel-rail resonances (peaks of the contact force per unit roughness) lie below them, lowered
    by the track's compliance, within 10 %."""
    f = np.arange(100.0, 700.0, 0.25)
    peaks = cg.nearest_peaks(cg.wheel_resonances(PRESET, f), cg.PAPER_MODES)
    np.testing.assert_allclose(peaks, cg.PAPER_MODES, rtol=2e-3)
    coupled = cg.nearest_peaks(cg.coupled_resonances(PRESET, f), cg.PAPER_MODES)
    assert np.all(coupled < cg.PAPER_MODES) and np.all(coupled > 0.9 * cg.PAPER_MODES)


def test_modal_term_is_the_single_degree_of_freedom_closed_form():
    """One wheel mode alone: H = 1/(m (w_n^2 - w^2 + 2 i z w_n w)); at w_n it is -i/(2 z m w_n^2)."""
    from jaxcorr.receptances.wheel import modal_receptance

    w = PRESET.wheel
    wn = 2 * np.pi * 141.7
    one = jc.replace(
        PRESET,
        {
            "wheel.modal_frequencies_hz": (141.7,),
            "wheel.modal_damping": (0.01,),
            "wheel.modal_masses": (710.0,),
        },
    ).wheel
    h = complex(modal_receptance(one, wn))
    assert h == pytest.approx(-1j / (2 * 0.01 * 710.0 * wn**2), rel=1e-12)
    assert len(w.modal_masses) == len(w.modal_damping) == 4


def test_rail_contacts_are_the_curving_closed_form():
    """The leading wheelset at the flange (y = y_f = 10 mm): xi = +-(l0/R - lambda y/r0) (inner +),
    eta = -psi cos(gamma), phi = sin(gamma)/r -+ cos(gamma)/R (inner -), r = r0 -+ lambda y; the outer
    normal load Q cos(gamma) + N_f sin(gamma) exceeds the inner Q cos(gamma) (no load transfer at the
    balancing cant)."""
    b = metro_bogie()
    st = bogie_curving(b, METRO_RADIUS, METRO_SPEED, METRO_CANT, CANT_BASE)
    y, psi, nf = float(st.lateral_offset[0]), float(st.angle_of_attack[0]), float(st.flange_force)
    assert y == pytest.approx(0.010) and nf > 0
    c = cc.rail_contacts(0)
    q = float(PRESET.contact.normal_load)
    xi_out = 0.75 / METRO_RADIUS - 0.10 * y / 0.42
    for rail, side, gamma in (("inner", -1, 0.025), ("outer", 1, 0.35)):
        k = c[rail]
        assert k.contact_angle == gamma
        assert k.xi == pytest.approx(side * xi_out, rel=1e-12)
        assert k.eta == pytest.approx(-psi * math.cos(gamma), rel=1e-12)
        r = 0.42 + side * 0.10 * y
        assert k.phi == pytest.approx(math.sin(gamma) / r + side * math.cos(gamma) / METRO_RADIUS, rel=1e-12)
    assert c["inner"].xi > 0 > c["outer"].xi and c["inner"].eta < 0 and c["outer"].eta < 0
    assert c["outer"].phi > 10 * c["inner"].phi > 0
    assert c["inner"].normal_load == pytest.approx(q * math.cos(0.025), rel=1e-12)
    assert c["outer"].normal_load == pytest.approx(q * math.cos(0.35) + nf * math.sin(0.35), rel=1e-12)
    assert c["outer"].normal_load > c["inner"].normal_load
    # the trailing wheelset has no flange force: both loads are Q cos(gamma_tread)
    t = cc.rail_contacts(1)
    assert t["outer"].normal_load == pytest.approx(q * math.cos(0.025), rel=1e-12)


def test_contact_shape_inverts_eq_14():
    for r_rail in (cc.INNER_RAIL_RADIUS, cc.OUTER_RAIL_RADIUS):
        s = jc.replace(PRESET, {"contact.d_over_a": cc.contact_shape(r_rail, 0.42)})
        g = geometry(s)
        assert float(g.a0 / g.b) == pytest.approx((0.42 / r_rail) ** (2 / 3), rel=1e-12)
    with pytest.raises(ValueError, match="rail_radius = -1"):
        cc.contact_shape(-1.0, 0.42)
    with pytest.raises(ValueError, match="wheelset = 2"):
        cc.rail_contacts(2)


def test_tractive_ratio_gives_back_the_curving_creepage():
    """tau = |Fx(xi, eta, phi)|/(mu N) from steady FASTSIM; the model's mean creepage at that tau (the
    inversion of :func:`jaxcorr.creep.law.steady_creepage`) is |xi| again."""
    from jaxcorr.creep.law import steady_creepage

    k = cc.rail_contacts(0)["inner"]
    s = cc.rail_system(k, grid=16)
    assert 0 < float(s.contact.tractive_ratio) < 1
    assert float(steady_creepage(s)) == pytest.approx(abs(k.xi), rel=1e-6)
    assert float(s.contact.spin) == k.phi and float(s.contact.lateral_creepage) == k.eta


def test_band_grid_is_inside_the_band():
    from jaxcorr.roughness import band_edges

    lam = cg.band_grid(np.array([3, 5]), 4)
    lo, hi = band_edges(np.array([3, 5]))
    assert lam.shape == (2, 4) and np.all(lam > lo[:, None]) and np.all(lam < hi[:, None])
    # cell centres in log: their geometric mean is the band centre
    np.testing.assert_allclose(np.exp(np.log(lam).mean(axis=1)), np.sqrt(lo * hi), rtol=1e-12)


@pytest.fixture(scope="module")
def quick_study():
    return cg.run(quick=True)


@pytest.mark.slow
def test_quick_study_shape(quick_study):
    s = quick_study
    assert s.name == "cologne"
    assert [(b.model, b.rail) for b in s.spectra] == [("linear", "inner"), ("linear", "outer")]
    for b in s.spectra:
        assert b.levels.shape == (cg.YEARS + 1, cg.BANDS.size)
        assert b.growth_per_pass.shape == (cg.BANDS.size,)
        np.testing.assert_allclose(b.levels[0], jc.roughness.iso3095_limit(cg.BANDS))
        assert np.all(np.isfinite(b.levels))
    assert all(a.growth_per_pass.shape == (4,) for a in s.ablations)
    assert s.ablations[0].ingredient.startswith("the study")
    assert len(s.statements) == 7 and len(s.marks) == 3


@pytest.mark.slow
def test_validate_cli_writes_the_csvs(tmp_path):
    from jaxcorr.cli import main

    main(["validate", "cologne", "--quick", "--out", str(tmp_path)])
    with open(tmp_path / "cologne_bands.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 2 * cg.BANDS.size
    assert {r["rail"] for r in rows} == {"inner", "outer"}
    assert [k for k in rows[0] if k.startswith("year_")] == [f"year_{y}" for y in range(cg.YEARS + 1)]
    for name in ("comparison", "ablations"):
        assert (tmp_path / f"cologne_{name}.csv").stat().st_size > 0
    assert (tmp_path / "cologne_spectra.png").stat().st_size > 0
