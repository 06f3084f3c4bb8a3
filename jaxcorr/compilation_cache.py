"""JAX's persistent compilation cache in the user's cache directory.

The programs jaxcorr compiles (growth maps, objectives and their gradients, forecasts, time-domain
passes) take seconds to compile and milliseconds to run. With the persistent cache on, a compiled
executable is written to disk and the next process that builds the same program loads it instead of
compiling it again. The cache key is a SHA-256 over the StableHLO program, the compile options, the
jaxlib version, the backend (platform and its version), the XLA flags and the devices, so a stale entry
is never used for a different program: it is simply not found again (see docs/performance_cache.md).

Where: `$JAXCORR_CACHE_DIR` if set, else by platform convention `$XDG_CACHE_HOME/jaxcorr`
(`~/.cache/jaxcorr`) on Linux, `~/Library/Caches/jaxcorr` on macOS, `%LOCALAPPDATA%\\jaxcorr\\Cache`
on Windows. `JAXCORR_NO_CACHE=1` turns it off. To clear it, delete the directory.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

CACHE_DIR_ENV = "JAXCORR_CACHE_DIR"
NO_CACHE_ENV = "JAXCORR_NO_CACHE"

# Programs that compile faster than this are not written (an eager jnp operation compiles in a few ms;
# writing every one of them would fill the directory with entries that save nothing).
MIN_COMPILE_TIME_S = 0.1


def default_cache_dir() -> Path:
    """The platform's user cache directory for jaxcorr (not created)."""
    if sys.platform == "win32":
        base = os.environ.get("LOCALAPPDATA") or str(Path.home() / "AppData" / "Local")
        return Path(base) / "jaxcorr" / "Cache"
    if sys.platform == "darwin":
        return Path.home() / "Library" / "Caches" / "jaxcorr"
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "jaxcorr"


def cache_disabled() -> bool:
    """True when `JAXCORR_NO_CACHE` is set to a true value (1, true, yes, on)."""
    return os.environ.get(NO_CACHE_ENV, "").strip().lower() in ("1", "true", "yes", "on")


def cache_dir(path: str | os.PathLike | None = None) -> Path:
    """The directory [`enable_compilation_cache`][jaxcorr.compilation_cache.enable_compilation_cache] uses:
    `path`, else `$JAXCORR_CACHE_DIR`, else
    [`default_cache_dir`][jaxcorr.compilation_cache.default_cache_dir]."""
    if path is not None:
        return Path(path)
    env = os.environ.get(CACHE_DIR_ENV)
    return Path(env) if env else default_cache_dir()


def enable_compilation_cache(
    path: str | os.PathLike | None = None, min_compile_time: float = MIN_COMPILE_TIME_S
) -> Path | None:
    """Turn on JAX's persistent compilation cache for this process, in `path` (default
    [`cache_dir`][jaxcorr.compilation_cache.cache_dir]). Returns the directory, or None when
    `JAXCORR_NO_CACHE` is set (nothing changed).

    min_compile_time: programs compiled faster than this (s) are not written. Call it before the first
    computation; calling it again with another directory moves the cache (JAX's in-memory handle on the
    old directory is reset). A directory that cannot be created raises OSError.

    Example:

    ```python
    import tempfile
    import jaxcorr as jc

    print(jc.enable_compilation_cache(tempfile.mkdtemp()))  # the cache directory, or None
    ```
    """
    if cache_disabled():
        return None
    import jax
    from jax.experimental.compilation_cache import compilation_cache as jax_cache

    if not (min_compile_time >= 0):
        raise ValueError(f"min_compile_time = {min_compile_time!r} s must be >= 0")
    directory = cache_dir(path).expanduser().resolve()
    directory.mkdir(parents=True, exist_ok=True)
    previous = jax.config.jax_compilation_cache_dir
    jax.config.update("jax_enable_compilation_cache", True)
    jax.config.update("jax_persistent_cache_min_compile_time_secs", float(min_compile_time))
    jax.config.update("jax_persistent_cache_min_entry_size_bytes", -1)
    if previous is not None and previous != str(directory):
        jax_cache.reset_cache()
    jax.config.update("jax_compilation_cache_dir", str(directory))
    return directory


def disable_compilation_cache() -> None:
    """Stop reading and writing the persistent cache in this process."""
    import jax
    from jax.experimental.compilation_cache import compilation_cache as jax_cache

    jax.config.update("jax_enable_compilation_cache", False)
    if jax.config.jax_compilation_cache_dir is not None:
        jax_cache.reset_cache()
    jax.config.update("jax_compilation_cache_dir", None)
