"""Several processes (one per host, or several on one host) on one sweep, with JAX's own multi-process
runtime `jax.distributed`: starting it with checked arguments (and the collectives a CPU needs), each
process's share of a sweep's chunks, and the gather of every process's results.

Every process runs the same program: `initialize` first (before any JAX computation), then the same
[`parameter_sweep`][jaxcorr.sweep.parameter_sweep] call. Chunk `c` of the sweep is computed by process
`c % n` on that process's own devices (`jax.local_devices()`), so the processes exchange nothing while
they compute; at the end one all-gather (`jax.experimental.multihost_utils.process_allgather`) gives
every process the whole result, in the order of one process's result and equal to it.

On CPU the gather needs a cross-process collectives implementation: `initialize` selects Gloo (over
TCP, built into jaxlib) unless one is configured (`jax_cpu_collectives_implementation`, e.g. `mpi`).
JAX 0.10 and 0.12 default to Gloo already; the explicit choice covers releases whose default is none.
"""

import numbers
import os
import time
import zlib

import jax
import numpy as np

# the variables JAX's own SLURM detection reads (jax/_src/clusters/slurm_cluster.py): present in the
# tasks of an `srun` job step
SLURM_VARS = ("SLURM_JOB_ID", "SLURM_STEP_NODELIST", "SLURM_NTASKS", "SLURM_PROCID", "SLURM_LOCALID")


def slurm_tasks() -> int:
    """Number of tasks of the SLURM job step (`srun`) this process is one of; 0 outside one."""
    if not all(v in os.environ for v in SLURM_VARS):
        return 0
    try:
        return int(os.environ["SLURM_NTASKS"])
    except ValueError:
        return 0


def check_arguments(coordinator=None, num_processes=None, process_id=None, names=None) -> None:
    """ValueError naming the argument, its value and the valid range unless `coordinator` is
    `HOST:PORT` (PORT in 1..65535), `num_processes` >= 1 and 0 <= `process_id` < `num_processes`
    (each may be None: found by JAX from the cluster's environment). `names`: the three names used in
    the messages (default the parameter names; the command line passes its flags)."""
    c_name, n_name, i_name = names or ("coordinator", "num_processes", "process_id")
    if coordinator is not None:
        host, sep, port = str(coordinator).rpartition(":")
        if not (sep and host and port.isdigit() and 1 <= int(port) <= 65535):
            raise ValueError(
                f"{c_name} = {coordinator!r}: expected HOST:PORT (process 0's host, PORT an integer "
                "in 1..65535)"
            )
    for name, value, low in ((n_name, num_processes, 1), (i_name, process_id, 0)):
        integer = isinstance(value, numbers.Integral) and not isinstance(value, bool)
        if value is not None and not (integer and value >= low):
            raise ValueError(f"{name} = {value!r}: need an integer >= {low}")
    if num_processes is not None and process_id is not None and not process_id < num_processes:
        raise ValueError(f"{i_name} = {process_id}: need 0 <= {i_name} < {n_name} = {num_processes}")


def cpu_collectives() -> None:
    """Select Gloo for the cross-process collectives on CPU unless an implementation is configured."""
    try:
        current = jax.config.jax_cpu_collectives_implementation
    except AttributeError:  # an older JAX: a boolean switch instead
        jax.config.update("jax_cpu_enable_gloo_collectives", True)
        return
    if current in (None, "none"):
        jax.config.update("jax_cpu_collectives_implementation", "gloo")


def initialize(coordinator=None, num_processes=None, process_id=None, timeout_s=300) -> None:
    """Start `jax.distributed` in this process; call it in every process before any JAX computation.

    coordinator: `HOST:PORT` where process 0 serves the coordination (a free port of its host);
    num_processes: number of processes; process_id: this one's, 0 to `num_processes - 1`; timeout_s:
    seconds to wait for all processes to connect. Arguments left None are found by JAX from the
    environment of a cluster job (SLURM `srun`, Open MPI, Cloud TPU, Kubernetes). One process
    (`num_processes = 1`) starts nothing; a second call is ignored.
    """
    check_arguments(coordinator, num_processes, process_id)
    if not (isinstance(timeout_s, (int, float)) and timeout_s > 0):
        raise ValueError(f"timeout_s = {timeout_s!r}: need a number of seconds > 0")
    if num_processes == 1 or jax.distributed.is_initialized():
        return
    cpu_collectives()
    try:
        jax.distributed.initialize(
            coordinator, num_processes, process_id, initialization_timeout=int(np.ceil(timeout_s))
        )
    except ValueError as err:  # JAX's own: an argument it could not find in the environment
        given = {"coordinator": coordinator, "num_processes": num_processes, "process_id": process_id}
        missing = [k for k, v in given.items() if v is None]
        raise ValueError(
            f"{', '.join(missing)} not given and not found in the environment (no SLURM, Open MPI, "
            f"Cloud TPU or Kubernetes job detected: {err}); give coordinator = 'HOST:PORT', "
            "num_processes >= 1 and 0 <= process_id < num_processes"
        ) from None


def share(n_chunks: int) -> range:
    """The chunks (indices in 0..n_chunks-1) this process computes: `process_index`, then every
    `process_count`-th one."""
    return range(jax.process_index(), n_chunks, jax.process_count())


def check_same(*arrays, label="sweep") -> None:
    """ValueError unless every process passed the same `arrays` (compared by checksum, collectively):
    processes given different sweeps would gather a meaningless result. One process: nothing."""
    if jax.process_count() == 1:
        return
    from jax.experimental import multihost_utils

    crc = 0
    for a in arrays:
        a = np.ascontiguousarray(a)
        crc = zlib.crc32(repr((a.dtype.str, a.shape)).encode() + a.tobytes(), crc)
    try:
        multihost_utils.sync_global_devices(f"jaxcorr {label} {crc:08x}")
    except AssertionError:
        raise ValueError(
            f"the {jax.process_count()} processes were given different {label}s (swept paths or values, "
            "system, speeds, wavelengths or chunk size): every process must make the same call"
        ) from None


def interleave(stacked, n_chunks):
    """(n_proc, m, ...) results, [p, k] being chunk k * n_proc + p -> (n_chunks, ...) in chunk order."""
    stacked = np.asarray(stacked)
    n_proc, m = stacked.shape[:2]
    return np.swapaxes(stacked, 0, 1).reshape((m * n_proc,) + stacked.shape[2:])[:n_chunks]


def gather_chunks(local, n_chunks, timings=None):
    """Every process's chunks -> (n_chunks, ...) in chunk order, on every process.

    local: (m, ...) this process's results, row k being chunk `share(n_chunks)[k]`, m =
    ceil(n_chunks / process_count) the same on every process (rows past its share are ignored).
    timings: a dict that receives `wait_s` (the barrier: waiting for the slowest process) and
    `gather_s` (the all-gather itself), in seconds."""
    local = np.asarray(local)
    if jax.process_count() == 1:
        if timings is not None:
            timings.update(wait_s=0.0, gather_s=0.0)
        return local[:n_chunks]
    from jax.experimental import multihost_utils

    t0 = time.perf_counter()
    multihost_utils.sync_global_devices("jaxcorr gather")
    t1 = time.perf_counter()
    stacked = multihost_utils.process_allgather(local)
    t2 = time.perf_counter()
    if timings is not None:
        timings.update(wait_s=t1 - t0, gather_s=t2 - t1)
    return interleave(stacked, n_chunks)


__all__ = ["check_arguments", "gather_chunks", "initialize", "interleave", "share", "slurm_tasks"]
