"""The stale-file cleanup must never remove a live writer's temporary file,
whatever PID namespace the writer runs in (issue 24, item 3)."""

import os
import shutil
import signal
import subprocess
import sys
import textwrap

import pytest

from granular_gas.atomic import clean_stale, write_text


def dead_pid():
    """A PID no process has here (a child's, reaped)."""
    proc = subprocess.Popen([sys.executable, "-c", ""])
    proc.wait()
    return proc.pid


def start_writer(target, prefix=(), forged_pid=None):
    """A writer inside atomic_path that holds its temporary file until killed."""
    forge = f"os.getpid = lambda: {forged_pid}\n" if forged_pid else ""
    code = textwrap.dedent(f"""\
        import os, time
        from granular_gas.atomic import atomic_path
        {forge}
        with atomic_path({str(target)!r}) as tmp:
            with open(tmp, "w") as fh:
                fh.write("half")
            print("ready", flush=True)
            time.sleep(120)
        """).replace("\n\n", "\n")
    proc = subprocess.Popen([*prefix, sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    line = proc.stdout.readline()
    if line.strip() != "ready":
        proc.kill()
        proc.wait()
        return None
    return proc


def temporaries(directory):
    return sorted(p.name for p in directory.iterdir() if p.name.endswith(".tmp"))


def stop(proc):
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)


def test_a_writer_whose_pid_means_nothing_here_keeps_its_temporary_file(tmp_path):
    # a writer in another PID namespace (another container sharing the host
    # name and the volume) puts a PID into the name that here is nobody's
    target = tmp_path / "run.csv"
    proc = start_writer(target, forged_pid=dead_pid())
    assert proc is not None
    try:
        (mine,) = temporaries(tmp_path)
        assert clean_stale(target) == []
        write_text(target, "other writer\n")  # a write of the same target cleans up first
        assert temporaries(tmp_path) == [mine]
    finally:
        stop(proc)
    # once the writer is gone, the next write removes its file
    write_text(target, "again\n")
    assert temporaries(tmp_path) == [] and target.read_text() == "again\n"


def test_a_writer_in_another_pid_namespace_keeps_its_temporary_file(tmp_path):
    if shutil.which("unshare") is None:
        pytest.skip("no unshare command")
    probe = subprocess.run(["unshare", "--pid", "--fork", "true"], capture_output=True)
    if probe.returncode != 0:
        pytest.skip(f"cannot create a PID namespace here (unshare: {probe.stderr.decode().strip()})")
    target = tmp_path / "run.csv"
    # the writer gets, in its namespace, a PID that is nobody's here (set through
    # ns_last_pid; the shell's next child takes the number after it)
    pid = dead_pid()
    setpid = f"echo {pid - 1} > /proc/sys/kernel/ns_last_pid && \"$@\""
    proc = start_writer(target, prefix=["unshare", "--pid", "--fork", "--mount-proc", "sh", "-c", setpid, "sh"])
    if proc is None:
        pytest.skip("cannot choose a PID inside a new PID namespace (ns_last_pid)")
    assert temporaries(tmp_path)[0].split(".")[-3] == str(pid)  # the name carries the namespace's PID
    assert proc is not None
    try:
        (mine,) = temporaries(tmp_path)
        write_text(target, "other writer\n")
        assert temporaries(tmp_path) == [mine]
    finally:
        stop(proc)
