"""Chunked and sharded evaluation: chunked maps and parameter sweeps equal the direct evaluation, and on
4 CPU devices they equal the 1-device result (a subprocess, because the device count is fixed when
JAX starts)."""

import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr.sweep import devices, map_chunked, parameter_sweep, product_sweep

SPEEDS = np.linspace(10.0, 60.0, 11)
LAM = np.linspace(0.02, 0.2, 37)


def test_chunked_map_equals_growth_map():
    s = jc.load_preset("afferrante2009")
    ref = jc.growth_map(s, SPEEDS, LAM)
    m = map_chunked(s, SPEEDS, LAM, chunk_points=3 * LAM.size)  # 4 chunks, the last one padded
    np.testing.assert_allclose(m.re_w1, ref.re_w1, rtol=1e-13, atol=0)
    np.testing.assert_allclose(m.min_re_w1, ref.min_re_w1, rtol=1e-13)
    np.testing.assert_allclose(m.dominant_wavelength, ref.dominant_wavelength, rtol=1e-12)
    summary = map_chunked(s, SPEEDS, LAM, chunk_points=2 * LAM.size, keep_map=False)
    assert summary.re_w1 is None
    np.testing.assert_allclose(summary.min_re_w1, ref.min_re_w1, rtol=1e-13)


def test_parameter_sweep_equals_one_system_at_a_time():
    s = jc.load_preset("afferrante2009")
    taus = np.array([0.2, 0.35, 0.5, 0.65, 0.8])
    res = parameter_sweep(
        s, {"contact.tractive_ratio": taus}, SPEEDS, LAM, chunk_points=2 * SPEEDS.size * LAM.size
    )
    for tau, g in zip(taus, res.worst, strict=False):
        ref = float(jc.worst_re_w1(jc.replace(s, {"contact.tractive_ratio": tau}), SPEEDS, LAM))
        assert g == pytest.approx(ref, rel=1e-12)
    grid = product_sweep(
        s, {"contact.tractive_ratio": taus[:2], "wheel.inertia": [10.0, 20.0, 40.0]}, SPEEDS, LAM
    )
    assert grid.shape == (2, 3) and grid.worst.size == 6
    assert grid.values["wheel.inertia"].tolist() == [10.0, 20.0, 40.0, 10.0, 20.0, 40.0]


def test_sweep_inputs_are_checked():
    s = jc.load_preset("afferrante2009")
    with pytest.raises(jc.ParameterError, match="contact.tractive_ratio"):
        parameter_sweep(s, {"contact.tractive_ratio": [0.5, 1.5]}, SPEEDS, LAM)
    with pytest.raises(ValueError, match="devices"):
        devices(len(devices()) + 1)


SCRIPT = textwrap.dedent("""
    import sys
    import jax, numpy as np
    jax.config.update("jax_enable_x64", True)
    import jaxcorr as jc
    from jaxcorr.sweep import map_chunked, parameter_sweep
    assert len(jax.devices()) == 4, jax.devices()
    names = sys.argv[1].split(",")
    out = {}
    for name in names:
        s = jc.load_preset(name)
        v, lam = np.linspace(10, 60, 13), np.linspace(0.03, 0.2, 33)
        m4 = map_chunked(s, v, lam, chunk_points=8 * lam.size, n_devices=4)
        m1 = map_chunked(s, v, lam, chunk_points=8 * lam.size, n_devices=1)
        ref = jc.growth_map(s, v, lam)
        out[name + " map"] = float(np.max(np.abs(m4.re_w1 - m1.re_w1) / np.abs(m1.re_w1)))
        out[name + " min"] = float(np.max(np.abs(m4.min_re_w1 - ref.min_re_w1) / np.abs(ref.min_re_w1)))
    s = jc.load_preset("afferrante2009")
    vals = {"contact.tractive_ratio": np.linspace(0.2, 0.8, 10)}
    w4 = parameter_sweep(s, vals, v, lam, chunk_points=4 * v.size * lam.size, n_devices=4).worst
    w1 = parameter_sweep(s, vals, v, lam, chunk_points=4 * v.size * lam.size, n_devices=1).worst
    out["sweep"] = float(np.max(np.abs(w4 - w1) / np.abs(w1)))
    from jaxcorr._worst import grid
    from jaxcorr.sweep import _sharding, devices
    x = jax.device_put(jax.numpy.asarray(v[:12]), _sharding(devices(4)))
    out["devices"] = len(grid(s, x, jax.numpy.asarray(lam)).sharding.device_set)
    print(repr(out))
""")


def run_on_four_devices(presets):
    # added to the session's flags (tests/conftest.py sets a compiler option there), not in their place
    flags = (os.environ.get("XLA_FLAGS", "") + " --xla_force_host_platform_device_count=4").strip()
    env = dict(os.environ, XLA_FLAGS=flags, JAX_PLATFORMS="cpu")
    run = subprocess.run(
        [sys.executable, "-c", SCRIPT, ",".join(presets)],
        capture_output=True,
        text=True,
        env=env,
        cwd=os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
        timeout=600,
    )
    assert run.returncode == 0, run.stderr[-2000:]
    result = eval(run.stdout.strip().splitlines()[-1])
    assert result.pop("devices") == 4  # the grid really ran on 4 devices
    for key, rel in result.items():
        assert rel <= 1e-12, (key, rel)


def test_four_cpu_devices_match_one_device():
    run_on_four_devices(["afferrante2009"])


@pytest.mark.slow
def test_four_cpu_devices_match_one_device_on_a_discrete_track():
    run_on_four_devices(["afferrante2009", "grassie_br_concrete"])
