"""Several processes on one sweep (jaxcorr.processes, `jax.distributed`): two local CPU processes
running `jaxcorr sweep` against a coordinator on localhost gather the same result as one process, written
by process 0 only; the arguments are checked before anything starts; the gathered chunks come back in
the order of one process."""

import os
import socket
import subprocess
import sys

import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr.cli import main
from jaxcorr.processes import check_arguments, gather_chunks, interleave, share
from jaxcorr.sweep import product_sweep

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# 9 systems x 5 speeds x 21 wavelengths in chunks of 2 systems: 5 chunks, 3 on process 0 and 2 on
# process 1, the last one padded
AXES = {"contact.tractive_ratio": np.linspace(0.2, 0.6, 3), "wheel.inertia": np.linspace(10.0, 40.0, 3)}
SPEEDS, LAM = np.linspace(10.0, 60.0, 5), np.linspace(0.02, 0.2, 21)
CHUNK_POINTS = 2 * SPEEDS.size * LAM.size
SWEEP_ARGS = [
    "sweep",
    "--vary",
    "contact.tractive_ratio=0.2:0.6:3",
    "--vary",
    "wheel.inertia=10:40:3",
    "--speeds",
    "10:60:5",
    "--wavelengths-mm",
    "20:200:21",
    "--chunk-points",
    str(CHUNK_POINTS),
]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def run_processes(argv_of, n, env_of=lambda i: {}, timeout=300):
    """Start `python -m jaxcorr` n times (argv_of(i) for process i) on CPU, outside any SLURM job unless
    env_of(i) says otherwise; wait for all, killing every one that is left on a failure or a timeout.
    Returns [(code, stdout, stderr)]."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("SLURM_")}
    env.update(JAX_PLATFORMS="cpu", PYTHONPATH=ROOT)
    procs = [
        subprocess.Popen(
            [sys.executable, "-m", "jaxcorr", *argv_of(i)],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=dict(env, **env_of(i)),
            cwd=ROOT,
        )
        for i in range(n)
    ]
    try:
        outputs = [p.communicate(timeout=timeout) for p in procs]
        return [(p.returncode, *o) for p, o in zip(procs, outputs, strict=True)]
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
                p.communicate()


def two_process_sweep(tmp_path, devices, slurm=False):
    """Two processes of `jaxcorr sweep` given the flags, or (slurm) none of them in the environment of a
    2-task `srun` step on this host."""
    data = tmp_path / "sweep.npz"
    port = free_port()
    argv = [*SWEEP_ARGS, "--devices", str(devices), "--data", str(data)]
    if slurm:
        step = {"SLURM_JOB_ID": "4242", "SLURM_STEP_NODELIST": "localhost", "SLURM_NTASKS": "2"}
        step.update(SLURM_STEP_NUM_NODES="1", JAX_COORDINATOR_PORT=str(port))
        runs = run_processes(
            lambda i: argv, 2, lambda i: dict(step, SLURM_PROCID=str(i), SLURM_LOCALID=str(i))
        )
    else:
        flags = ["--coordinator", f"127.0.0.1:{port}", "--num-processes", "2", "--process-id"]
        runs = run_processes(lambda i: [*argv, *flags, str(i)], 2)
    for i, (code, _, err) in enumerate(runs):
        assert code == 0, (i, err[-3000:])
    (_, out0, _), (_, out1, _) = runs
    assert "on 2 processes" in out0 and f"wrote {data}" in out0
    # process 1 computed its share and reports nothing (Gloo itself may say that it connected)
    assert [line for line in out1.splitlines() if not line.startswith("[Gloo]")] == []
    assert os.listdir(tmp_path) == ["sweep.npz"]
    ref = product_sweep(
        jc.load_preset("afferrante2009"), AXES, SPEEDS, LAM, chunk_points=CHUNK_POINTS, n_devices=1
    )
    got = np.load(data)
    for path in AXES:
        np.testing.assert_array_equal(got[path], ref.values[path])
    np.testing.assert_allclose(got["worst_re_w1_w"], ref.worst, rtol=1e-12, atol=0)
    np.testing.assert_allclose(got["wavelength_m"], ref.wavelength, rtol=1e-12, atol=0)
    np.testing.assert_allclose(got["speed_m_per_s"], ref.speed, rtol=1e-12, atol=0)
    assert np.unique(ref.worst).size == ref.worst.size  # distinct values: a reordering would show


def test_two_processes_gather_the_one_process_result(tmp_path):
    two_process_sweep(tmp_path, devices=1)


@pytest.mark.slow
def test_two_processes_of_two_devices_each(tmp_path):
    # the chunks are split over each process's 2 devices too (chunk sizes even): equal to round-off
    two_process_sweep(tmp_path, devices=2)


@pytest.mark.slow
def test_two_tasks_of_a_slurm_step_find_each_other_without_flags(tmp_path):
    two_process_sweep(tmp_path, devices=1, slurm=True)


@pytest.mark.slow
def test_processes_given_different_sweeps_stop_with_an_error(tmp_path):
    port = free_port()
    flags = ["--coordinator", f"127.0.0.1:{port}", "--num-processes", "2", "--process-id"]
    speeds = ["10:60:5", "10:60:6"]
    argv = [*SWEEP_ARGS, "--data", str(tmp_path / "s.csv")]
    runs = run_processes(lambda i: [*argv, "--speeds", speeds[i], *flags, str(i)], 2)
    for code, _, err in runs:
        assert code == 2 and "the 2 processes were given different sweeps" in err, err[-2000:]
    assert os.listdir(tmp_path) == []


def test_gathered_chunks_come_back_in_chunk_order():
    # 3 processes, 7 chunks: process p holds chunks p, p + 3, p + 6 (NaN where it has none)
    stacked = np.full((3, 3, 2), np.nan)
    for c in range(7):
        stacked[c % 3, c // 3] = [c, -c]
    np.testing.assert_array_equal(interleave(stacked, 7), [[c, -c] for c in range(7)])
    assert list(share(5)) == [0, 1, 2, 3, 4]  # one process: every chunk
    local = np.arange(12.0).reshape(3, 2, 2)
    timings = {}
    np.testing.assert_array_equal(gather_chunks(local, 2, timings), local[:2])
    assert timings == {"wait_s": 0.0, "gather_s": 0.0}


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        ({"coordinator": "localhost"}, "coordinator = 'localhost': expected HOST:PORT"),
        ({"coordinator": "localhost:0"}, "1..65535"),
        ({"coordinator": ":1234"}, "HOST:PORT"),
        ({"num_processes": 0}, "num_processes = 0: need an integer >= 1"),
        ({"num_processes": 2.5}, "num_processes = 2.5"),
        ({"process_id": -1}, "process_id = -1: need an integer >= 0"),
        ({"num_processes": 2, "process_id": 2}, "process_id = 2: need 0 <= process_id < num_processes = 2"),
    ],
)
def test_process_arguments_are_checked(kwargs, needle):
    with pytest.raises(ValueError, match=needle.replace("(", r"\(").replace(".", r"\.")):
        check_arguments(**kwargs)


@pytest.mark.parametrize(
    "extra, needle",
    [
        (["--num-processes", "0"], "--num-processes = 0: need an integer >= 1"),
        (["--num-processes", "2", "--process-id", "2"], "--process-id = 2: need 0 <= --process-id <"),
        (["--coordinator", "host:99999", "--num-processes", "2", "--process-id", "0"], "--coordinator"),
        (["--num-processes", "2", "--process-id", "1"], "need --coordinator too"),
        (["--coordinator", "localhost:1234", "--num-processes", "2"], "need --process-id too"),
    ],
)
def test_bad_process_flags_exit_2_and_start_nothing(tmp_path, capsys, monkeypatch, extra, needle):
    for key in [k for k in os.environ if k.startswith("SLURM_")]:
        monkeypatch.delenv(key)
    code = main([*SWEEP_ARGS, "--data", str(tmp_path / "s.csv"), *extra])
    out, err = capsys.readouterr()
    assert code == 2 and err.startswith("jaxcorr: error:") and needle in err, err
    assert err.count("\n") == 1 and os.listdir(tmp_path) == []
