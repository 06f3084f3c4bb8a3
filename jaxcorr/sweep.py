"""Large evaluations in bounded memory, spread over devices and processes: speed–wavelength maps
evaluated in chunks of speeds, and parameter sweeps (a batch of Systems under `vmap`) in chunks of
systems, each chunk sharded along its batch axis over the process's devices (`jax.local_devices()`) with
`jax.sharding`.

Memory: one chunk holds `chunk_points` grid points (default 2^20, about 8 MB per float64 field; the
evaluation keeps a few tens of fields alive), whatever the total, so 10^8 points run in the memory of
10^6. A map keeps its full (n_s, n_l) grid on the host only if `keep_map` (10^8 points = 800 MB).

Several processes or hosts (parameter sweeps): start every process with
[`jaxcorr.processes.initialize`][jaxcorr.processes.initialize] (JAX's `jax.distributed`: coordinator
address, number of processes, process id; found by JAX under SLURM `srun`, Open MPI, Cloud TPU and
Kubernetes) before any computation, then make the same [`parameter_sweep`][jaxcorr.sweep.parameter_sweep]
call in every process. Chunk `c` is computed by process `c % n` on its own devices, and one all-gather at
the end gives every process the whole result, equal to the one-process result (`jaxcorr sweep
--coordinator HOST:PORT --num-processes N --process-id I` does this and writes the file on process 0
only). [`map_chunked`][jaxcorr.sweep.map_chunked] is not split over processes: each process evaluates
the whole map on its own devices.
"""

import dataclasses
import time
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
from .processes import check_same, gather_chunks, share
from .progress import Progress
from .receptances import check_frequencies

CHUNK_POINTS = 2**20


def devices(n=None):
    """The first `n` devices of this process, `jax.local_devices()` (all if None: with one process,
    every device); a ValueError if fewer exist."""
    available = jax.local_devices()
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
        raise ValueError(
            f"n_devices = {n}: need 1 <= n_devices <= {len(available)} available to this process{hint}"
        )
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
    """Pad the leading axis of `a` to `size` by repeating its last entry (results are trimmed)."""
    extra = size - a.shape[0]
    return a if extra == 0 else np.concatenate([a, np.repeat(a[-1:], extra, axis=0)])


def map_chunked(
    system, speeds, wavelengths, chunk_points=CHUNK_POINTS, n_devices=None, keep_map=True, progress=False
):
    """[`jaxcorr.growth_map`][jaxcorr.growth.growth_map] (speeds (n_s,) m/s, wavelengths (n_l,) m, Re(W1)
    in W) evaluated in chunks of speeds, each sharded over `n_devices` devices of this process (all by
    default); not split over processes. Same result to
    round-off. keep_map=False returns `re_w1 = None` and keeps only the per-speed summary (bounded memory
    for any number of speeds).

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    m = jc.map_chunked(system, np.linspace(10.0, 60.0, 51), np.linspace(0.02, 0.2, 91), chunk_points=1000)
    print(m.dominant_frequency.shape)  # (51,) Hz, as jc.growth_map gives
    ```
    """
    check_grid(speeds, wavelengths)
    v, lam = np.asarray(speeds, dtype=float), np.asarray(wavelengths, dtype=float)
    check_frequencies(system.track, grid_frequencies(v, lam))
    check_wavelengths(system, lam)
    devs = devices(n_devices)
    sharding = _sharding(devs)
    rows = _chunk_size(lam.size, v.size, len(devs), chunk_points)
    lam_j = jnp.asarray(lam)
    # the same table and the same table rule as growth_map, so both agree to round-off
    grid_table = grid_receptance_table(system, jnp.asarray(v), lam_j)
    out = {k: [] for k in ("min", "lam", "map")}
    n_chunks = -(-v.size // rows)
    bar = Progress(n_chunks, "map", enabled=progress)
    for c in range(n_chunks):
        part = v[c * rows : (c + 1) * rows]
        chunk = jax.device_put(jnp.asarray(_pad(part, rows)), sharding)
        re_t = grid(system, chunk, lam_j, grid_table)
        re, mins, lam_star = summarise(system, chunk, lam_j, re_t, grid_table)[:3]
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
    worst (n,) W, min over speeds and wavelengths of Re(W1); wavelength (n,) m, `λ*` there; speed (n,)
    m/s, the worst speed; shape: the grid shape for [`product`][jaxcorr.sweep.product] sweeps, else
    (n,). A registered pytree (shape is static)."""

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
    """System whose leaves at `paths` are the batch arrays, and the matching vmap in_axes pytree."""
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
    system,
    values,
    speeds,
    wavelengths,
    chunk_points=CHUNK_POINTS,
    n_devices=None,
    progress=False,
    timings=None,
):
    """Worst growth (min over the speeds x wavelengths grid, `λ*` refined) for each system of a sweep.

    values: {path: (n,)} zipped values (use [`product`][jaxcorr.sweep.product] for every combination);
    each value is checked against the parameter's valid range first. speeds (n_s,) m/s, wavelengths
    (n_l,) m. The n systems are evaluated with `vmap` in chunks of `chunk_points` grid points, each
    sharded over `n_devices` devices of this process (all by default). Returns a
    [`Sweep`][jaxcorr.sweep.Sweep].

    Several processes (after [`jaxcorr.processes.initialize`][jaxcorr.processes.initialize]): every
    process makes the same call (checked, a ValueError otherwise); chunk `c` runs on process `c % n`,
    and every process returns the whole, gathered result; `progress` is shown by process 0 only, for
    its own chunks. timings: a dict that receives `chunks` (this process's), `compute_s`, `check_s`
    (the start-up comparison of the calls), `wait_s` (waiting for the slowest process) and `gather_s`,
    in seconds.

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    values = {"contact.tractive_ratio": np.array([0.1, 0.3, 0.5])}  # tau (-)
    sweep = jc.parameter_sweep(system, values, np.array([30.0]), np.linspace(0.03, 0.12, 31))
    print(sweep.worst, sweep.wavelength)  # W and m, one per tractive ratio
    ```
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
    n_chunks = -(-n // size)
    timings = {} if timings is None else timings
    t0 = time.perf_counter()
    leaves = jax.tree_util.tree_leaves(system)
    check_same(np.array(paths), v, lam, np.array([size]), *arrays, *map(np.asarray, leaves))
    t1 = time.perf_counter()
    mine = share(n_chunks)
    # one row per chunk of this process (worst, lambda*, speed), as many rows on every process
    local = np.full(
        (-(-n_chunks // jax.process_count()), size, 3), np.nan, jax.dtypes.canonicalize_dtype(float)
    )
    label = "sweep" if jax.process_count() == 1 else f"sweep, process 0 of {jax.process_count()}"
    bar = Progress(len(mine), label, enabled=progress and jax.process_index() == 0)
    fn = None
    v_j, lam_j = jnp.asarray(v), jnp.asarray(lam)
    for k, c in enumerate(mine):
        parts = [a[c * size : (c + 1) * size] for a in arrays]
        chunk = [jax.device_put(jnp.asarray(_pad(p, size)), sharding) for p in parts]
        batch, axes = _batched(system, paths, chunk)
        fn = fn or _sweep_fn(axes)
        local[k] = np.stack([np.asarray(r) for r in fn(batch, v_j, lam_j)], axis=-1)
        bar.update(k + 1)
    bar.close()
    timings.update(chunks=len(mine), check_s=t1 - t0, compute_s=time.perf_counter() - t1)
    rows = gather_chunks(local, n_chunks, timings).reshape(-1, 3)[:n]
    worst, lam_star, v_star = (np.ascontiguousarray(rows[:, j]) for j in range(3))
    return Sweep(
        values=dict(zip(paths, arrays, strict=False)),
        worst=worst,
        wavelength=lam_star,
        speed=v_star,
        shape=(n,),
    )


def product_sweep(system, axes, speeds, wavelengths, **kwargs):
    """[`parameter_sweep`][jaxcorr.sweep.parameter_sweep] over every combination of `axes` = {path: 1-D
    values in the parameters' SI units}; speeds (n_s,) m/s, wavelengths (n_l,) m. The result's arrays are
    flat (worst in W, wavelength in m, speed in m/s), `shape` gives the grid (one axis per path, in order).

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    axes = {"contact.tractive_ratio": np.array([0.1, 0.5]), "contact.normal_load": np.array([6e4, 1e5])}
    sweep = jc.product_sweep(system, axes, np.array([30.0]), np.linspace(0.03, 0.12, 31))
    print(sweep.shape, sweep.worst.reshape(sweep.shape))  # (2, 2) grid of worst growth (W)
    ```
    """
    flat, shape = product(axes)
    res = parameter_sweep(system, flat, speeds, wavelengths, **kwargs)
    return dataclasses.replace(res, shape=shape)


__all__ = ["Sweep", "devices", "map_chunked", "parameter_sweep", "product", "product_sweep"]
