"""Large evaluations in bounded memory, spread over every device: speed–wavelength maps evaluated in
chunks of speeds, and parameter sweeps (a batch of Systems under ``vmap``) in chunks of systems, each
chunk sharded along its batch axis over ``jax.devices()`` with ``jax.sharding``.

Memory: one chunk holds ``chunk_points`` grid points (default 2^20, about 8 MB per float64 field; the
evaluation keeps a few tens of fields alive), whatever the total, so 10^8 points run in the memory of
10^6. A map keeps its full (n_s, n_l) grid on the host only if ``keep_map`` (10^8 points = 800 MB).

Several hosts: start every process with ``jax.distributed.initialize()`` (coordinator address, number of
processes, process id; automatic on Cloud TPU and SLURM) before any computation; ``jax.devices()`` then
lists the devices of all hosts and the same call shards over them, each process feeding its own devices.
"""

import dataclasses
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np
from jax.sharding import Mesh, NamedSharding, PartitionSpec

from ._checks import check_count, check_grid, grid_frequencies
from ._worst import grid, grid_receptance_table, locate, summarise
from .coupling import check_wavelengths
from .growth import GrowthMap
from .params import get, replace, resolve_path, set_names
from .progress import Progress
from .receptances import check_frequencies

CHUNK_POINTS = 2**20


def devices(n=None):
    """The first ``n`` of ``jax.devices()`` (all if None); a clear error if fewer exist."""
    available = jax.devices()
    if n is None:
        return available
    n = int(n)
    if not 1 <= n <= len(available):
        hint = (
            " (on CPU, set XLA_FLAGS=--xla_force_host_platform_device_count=N before JAX starts, "
            "as `jaxcorr --devices N` does)"
            if available[0].platform == "cpu"
            else ""
        )
        raise ValueError(f"n_devices = {n}: need 1 <= n_devices <= {len(available)} available{hint}")
    return available[:n]


def _sharding(devs):
    return NamedSharding(Mesh(np.array(devs), ("batch",)), PartitionSpec("batch"))


def _chunk_size(per_item, n_items, n_dev, chunk_points):
    """Items per chunk: as many as fit in chunk_points, a multiple of the device count, <= needed."""
    check_count("chunk_points", chunk_points)
    size = max(chunk_points // max(per_item, 1), 1)
    size = max(n_dev, size - size % n_dev)
    needed = -(-n_items // n_dev) * n_dev
    return min(size, needed)


def _pad(a, size):
    """Pad the leading axis of ``a`` to ``size`` by repeating its last entry (results are trimmed)."""
    extra = size - a.shape[0]
    return a if extra == 0 else np.concatenate([a, np.repeat(a[-1:], extra, axis=0)])


def map_chunked(
    system, speeds, wavelengths, chunk_points=CHUNK_POINTS, n_devices=None, keep_map=True, progress=False
):
    """:func:`jaxcorr.growth_map` evaluated in chunks of speeds, each sharded over ``n_devices``
    devices (all by default). Same result to round-off. keep_map=False returns ``re_w1 = None`` and keeps
    only the per-speed summary (bounded memory for any number of speeds)."""
    check_grid(speeds, wavelengths)
    v, lam = np.asarray(speeds, dtype=float), np.asarray(wavelengths, dtype=float)
    check_frequencies(system.track, grid_frequencies(v, lam))
    check_wavelengths(system, lam)
    devs = devices(n_devices)
    sharding = _sharding(devs)
    rows = _chunk_size(lam.size, v.size, len(devs), chunk_points)
    lam_j = jnp.asarray(lam)
    # the same table and the same table rule as growth_map, so both agree to round-off
    grid_table = grid_receptance_table(system.track, jnp.asarray(v), lam_j)
    out = {k: [] for k in ("min", "lam", "map")}
    n_chunks = -(-v.size // rows)
    bar = Progress(n_chunks, "map", enabled=progress)
    for c in range(n_chunks):
        part = v[c * rows : (c + 1) * rows]
        chunk = jax.device_put(jnp.asarray(_pad(part, rows)), sharding)
        re_t = grid(system, chunk, lam_j, grid_table)
        re, mins, lam_star, _ = summarise(system, chunk, lam_j, re_t, grid_table)
        n = part.size
        out["min"].append(np.asarray(mins)[:n])
        out["lam"].append(np.asarray(lam_star)[:n])
        if keep_map:
            out["map"].append(np.asarray(re)[:n])
        bar.update(c + 1)
    bar.close()
    lam_star = np.concatenate(out["lam"])
    return GrowthMap(
        speeds=v,
        wavelengths=lam,
        re_w1=np.concatenate(out["map"]) if keep_map else None,
        min_re_w1=np.concatenate(out["min"]),
        dominant_wavelength=lam_star,
        dominant_frequency=v / lam_star,
    )


@dataclasses.dataclass(frozen=True)
class Sweep:
    """Worst growth of each system of a parameter sweep. values: {path: (n,)} the swept values;
    worst (n,) W, min over speeds and wavelengths of Re(W1); wavelength (n,) m, lambda* there;
    speed (n,) m/s, the worst speed; shape: the grid shape for :func:`product` sweeps, else (n,).
    A registered pytree (shape is static)."""

    values: dict
    worst: Any
    wavelength: Any
    speed: Any
    shape: tuple


jax.tree_util.register_dataclass(
    Sweep, data_fields=["values", "worst", "wavelength", "speed"], meta_fields=["shape"]
)


def product(values):
    """{path: 1-D values} -> ({path: flattened (n,)}, grid shape): every combination (C order)."""
    axes = [np.asarray(a, dtype=float) for a in values.values()]
    mesh = np.meshgrid(*axes, indexing="ij")
    return {p: m.ravel() for p, m in zip(values, mesh, strict=False)}, tuple(a.size for a in axes)


def _worst_of(system, speeds, wavelengths):
    p = locate(system, speeds, None, wavelengths)
    return p.value, p.wavelength, speeds[p.speed_index]


def _batched(system, paths, arrays):
    """System whose leaves at ``paths`` are the batch arrays, and the matching vmap in_axes pytree."""
    batch = system
    for p, a in zip(paths, arrays, strict=False):
        batch = _set_leaf(batch, p, a)
    axes = jax.tree_util.tree_map(lambda _: None, system)
    for p in paths:
        axes = _set_leaf(axes, p, 0)
    return batch, axes


def _set_leaf(tree, path, value):
    return set_names(tree, resolve_path(tree, path), value)


_SWEEP_FNS = {}


def _sweep_fn(axes):
    leaves = jax.tree_util.tree_leaves(axes, is_leaf=lambda x: x is None)
    key = (jax.tree_util.tree_structure(axes), tuple(leaves))
    if key not in _SWEEP_FNS:
        _SWEEP_FNS[key] = jax.jit(jax.vmap(_worst_of, in_axes=(axes, None, None)))
    return _SWEEP_FNS[key]


def parameter_sweep(
    system, values, speeds, wavelengths, chunk_points=CHUNK_POINTS, n_devices=None, progress=False
):
    """Worst growth (min over the speeds x wavelengths grid, lambda* refined) for each system of a sweep.

    values: {path: (n,)} zipped values (use :func:`product` for every combination); each value is
    checked against the parameter's valid range first. The n systems are evaluated with ``vmap`` in
    chunks of ``chunk_points`` grid points, sharded over ``n_devices`` devices. Returns a :class:`Sweep`.
    """
    check_grid(speeds, wavelengths)
    v, lam = np.asarray(speeds, dtype=float), np.asarray(wavelengths, dtype=float)
    paths = list(values)
    arrays = [np.atleast_1d(np.asarray(values[p], dtype=float)) for p in paths]
    n = arrays[0].size
    if any(a.ndim != 1 or a.size != n for a in arrays):
        raise ValueError(
            f"sweep values must be 1-D arrays of one length, got shapes {[a.shape for a in arrays]}"
        )
    for p, a in zip(paths, arrays, strict=False):
        get(system, p)
        replace(system, {p: a})  # range check of every value, naming the path
    check_frequencies(system.track, grid_frequencies(v, lam))
    check_wavelengths(system, lam)
    devs = devices(n_devices)
    sharding = _sharding(devs)
    size = _chunk_size(v.size * lam.size, n, len(devs), chunk_points)
    fn = None
    out = ([], [], [])
    n_chunks = -(-n // size)
    bar = Progress(n_chunks, "sweep", enabled=progress)
    v_j, lam_j = jnp.asarray(v), jnp.asarray(lam)
    for c in range(n_chunks):
        parts = [a[c * size : (c + 1) * size] for a in arrays]
        chunk = [jax.device_put(jnp.asarray(_pad(p, size)), sharding) for p in parts]
        batch, axes = _batched(system, paths, chunk)
        fn = fn or _sweep_fn(axes)
        res = fn(batch, v_j, lam_j)
        for acc, r in zip(out, res, strict=False):
            acc.append(np.asarray(r)[: parts[0].size])
        bar.update(c + 1)
    bar.close()
    worst, lam_star, v_star = (np.concatenate(a) for a in out)
    return Sweep(
        values=dict(zip(paths, arrays, strict=False)),
        worst=worst,
        wavelength=lam_star,
        speed=v_star,
        shape=(n,),
    )


def product_sweep(system, axes, speeds, wavelengths, **kwargs):
    """:func:`parameter_sweep` over every combination of ``axes`` = {path: 1-D values}; the result's
    arrays are flat, ``shape`` gives the grid (one axis per path, in order)."""
    flat, shape = product(axes)
    res = parameter_sweep(system, flat, speeds, wavelengths, **kwargs)
    return dataclasses.replace(res, shape=shape)


__all__ = ["Sweep", "devices", "map_chunked", "parameter_sweep", "product", "product_sweep"]
