"""`jax.jit` with XLA compiler options for the programs that run faster under them, portable across XLA
versions.

JAX accepts compiler options on top-level programs only: a jitted function given options cannot be
called inside another trace (`jit`, `grad`, `vmap`). `options_jit`
therefore compiles with the options when it is called with concrete arguments and falls back to the plain
`jit` (inlined into the caller's program, which uses the caller's options) inside a trace.

XLA refuses an option it does not know (`INVALID_ARGUMENT: No such compile option`), and its set of
options changes between releases (`xla_cpu_use_fusion_emitters` is gone from recent ones). The options
are therefore probed against the running XLA once per process, on the first concrete call, by compiling a
one-operation program with them: unknown options are dropped, with a debug line on the `jaxcorr`
logger, and the program is compiled with the rest. An option changes how XLA generates code, never what
the program computes to round-off, so a dropped option changes the speed only. The options are part of
JAX's compilation-cache key, so a cached program compiled under other options is never reused.
"""

import functools
import logging
import re

import jax

LOGGER = logging.getLogger("jaxcorr")

# The CPU compiler's fast-math mode with every semantic that changes a result honoured: NaN and infinity
# handling, IEEE division and the exact library functions (sqrt, exp, ...). What remains is the freedom to
# reassociate, to contract a multiply and an add into one fused multiply-add and to ignore the sign of zero;
# with it the fusion emitter vectorises long elementwise chains with a reduction (the FASTSIM march) that it
# otherwise leaves scalar.
REASSOCIATE_OPTIONS = {
    "xla_cpu_enable_fast_math": True,
    "xla_cpu_fast_math_honor_nans": True,
    "xla_cpu_fast_math_honor_infs": True,
    "xla_cpu_fast_math_honor_division": True,
    "xla_cpu_fast_math_honor_functions": True,
}

_UNKNOWN = re.compile(r"No such compile option: '([^']+)'")


def _compiles(options: dict) -> str | None:
    """None if a one-operation program compiles under `options` on the default backend; else the name
    XLA gives as unknown (or the first option, if its message names none)."""
    try:
        jax.jit(lambda x: x + 1, compiler_options=options).lower(1.0).compile()
    except Exception as error:  # XLA's runtime error type moved between releases
        found = _UNKNOWN.search(str(error))
        if found is None or found.group(1) not in options:
            return next(iter(options))
        return found.group(1)
    return None


@functools.cache
def _known(items: tuple) -> tuple:
    options = dict(items)
    while options:
        unknown = _compiles(options)
        if unknown is None:
            break
        LOGGER.debug(
            "XLA compile option %s=%r is unknown to this XLA (jaxlib %s): dropped",
            unknown,
            options[unknown],
            jax.__version__,
        )
        del options[unknown]
    return tuple(options.items())


def supported_options(options: dict) -> dict:
    """The part of the XLA compile `options` (dict, name -> value) that the running XLA accepts, in the
    same order; probed once per process for each set of options (a few tens of milliseconds)."""
    return dict(_known(tuple(options.items())))


def options_jit(fun, options):
    """`jax.jit(fun)`, compiled with those of the XLA `options` (dict) that the running XLA knows when it
    is called with concrete arguments; inside another trace the plain `jit`.

    Example:
        `options_jit(f, {"xla_cpu_enable_fast_math": True})(x)` compiles `f` once with the option
        (dropped, with a debug log line, where this XLA does not know it) and returns `f(x)`.
    """
    nested = jax.jit(fun)

    @functools.cache
    def top():
        return jax.jit(fun, compiler_options=supported_options(options))

    @functools.wraps(fun)
    def call(*args, **kwargs):
        leaves = jax.tree_util.tree_leaves((args, kwargs))
        if any(isinstance(x, jax.core.Tracer) for x in leaves):
            return nested(*args, **kwargs)
        return top()(*args, **kwargs)

    call.trace = lambda *args, **kwargs: top().trace(*args, **kwargs)
    call.lower = lambda *args, **kwargs: top().lower(*args, **kwargs)
    return call


__all__ = ["REASSOCIATE_OPTIONS", "options_jit", "supported_options"]
