"""`jax.jit` with XLA compiler options for the programs that run faster under them.

JAX accepts compiler options on top-level programs only: a jitted function given options cannot be
called inside another trace (`jit`, `grad`, `vmap`). `options_jit` therefore compiles with the
options when it is called with concrete arguments and falls back to the plain `jit` (inlined into the
caller's program, which uses the caller's options) inside a trace. Options a backend does not know are
ignored by it. The options are part of JAX's compilation-cache key, so a cached program compiled under
other options is never reused.
"""

import functools

import jax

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


def options_jit(fun, options):
    """`jax.jit(fun)`, compiled with the XLA `options` (dict) when called with concrete arguments;
    inside another trace the plain `jit`."""
    nested = jax.jit(fun)
    top = jax.jit(fun, compiler_options=options)

    @functools.wraps(fun)
    def call(*args, **kwargs):
        leaves = jax.tree_util.tree_leaves((args, kwargs))
        if any(isinstance(x, jax.core.Tracer) for x in leaves):
            return nested(*args, **kwargs)
        return top(*args, **kwargs)

    call.trace = top.trace
    call.lower = top.lower
    return call


__all__ = ["REASSOCIATE_OPTIONS", "options_jit"]
