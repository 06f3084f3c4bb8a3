import logging

import jax
import numpy as np

import jaxcorr as jc
from jaxcorr._compile import REASSOCIATE_OPTIONS, options_jit, supported_options

UNKNOWN = "xla_jaxcorr_no_such_option"


def test_unknown_option_dropped_with_a_debug_line(caplog):
    with caplog.at_level(logging.DEBUG, logger="jaxcorr"):
        kept = supported_options({**REASSOCIATE_OPTIONS, UNKNOWN: True})
    assert kept == REASSOCIATE_OPTIONS
    assert any(UNKNOWN in record.getMessage() for record in caplog.records)


def test_all_known_options_kept_in_order():
    assert list(supported_options(REASSOCIATE_OPTIONS)) == list(REASSOCIATE_OPTIONS)
    assert supported_options({}) == {}


def test_program_with_an_unknown_option_runs_and_gives_the_same_numbers():
    system = jc.load_preset("afferrante2009")
    speeds = np.array([20.0, 35.0])[:, None]
    wavelengths = np.linspace(0.03, 0.1, 5)[None, :]

    def re_w1(system, speeds, wavelengths):
        return jc.w1(system, speeds, wavelengths).real

    forced = options_jit(re_w1, {UNKNOWN: 1, "xla_cpu_enable_fast_math": False})
    expected = jax.jit(re_w1)(system, speeds, wavelengths)
    got = forced(system, speeds, wavelengths)
    np.testing.assert_allclose(got, expected, rtol=1e-13, atol=0.0)
    # lowering and compiling on their own (what the benchmarks and the start-up checks do) work too
    assert forced.lower(system, speeds, wavelengths).compile() is not None


def test_inside_a_trace_the_plain_jit_is_inlined():
    forced = options_jit(lambda x: 2.0 * x, {UNKNOWN: True})
    np.testing.assert_allclose(jax.grad(lambda x: forced(x) ** 2)(3.0), 24.0)
    np.testing.assert_allclose(jax.vmap(forced)(np.arange(3.0)), [0.0, 2.0, 4.0])
