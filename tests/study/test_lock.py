"""The output-folder lock: a second run is refused, a stale lock is recovered."""

import json
import os
import signal
import socket
import subprocess
import sys

import pytest

from ringsuite.errors import RingsuiteError
from ringsuite.study.lock import LOCK_NAME, FolderLock, holder_alive, read_holder
from ringsuite.study.runner import run_study
from tests.study.test_runner import CALLS, _write

HOLD = """\
import sys, time
from ringsuite.study.lock import FolderLock
FolderLock(sys.argv[1]).acquire()
print("locked", flush=True)
time.sleep(120)
"""


def _dead_pid() -> int:
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    return p.pid


def test_second_run_is_refused_and_a_killed_holder_is_recovered(tmp_path, capsys):
    out = tmp_path / "r"
    holder = subprocess.Popen([sys.executable, "-c", HOLD, str(out)], stdout=subprocess.PIPE,
                              text=True)
    try:
        assert holder.stdout.readline().strip() == "locked"
        with pytest.raises(RingsuiteError) as info:
            run_study(_write(tmp_path), out, jobs=1, progress=False)
        msg = str(info.value)
        assert f"pid {holder.pid} on host {socket.gethostname()!r}, started 20" in msg
        assert f"delete {out / LOCK_NAME}" in msg
        assert CALLS == [] and not (out / "count.h5").exists()
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait()
    # the holder died with SIGKILL: its lock file stays, and is detected as stale
    assert read_holder(out / LOCK_NAME).pid == holder.pid
    s = run_study(_write(tmp_path), out, jobs=1, progress=False)
    assert len(s.computed) == 4
    assert f"removed the stale lock {out / LOCK_NAME} (pid {holder.pid}" in capsys.readouterr().err
    assert not (out / LOCK_NAME).exists()


def _lock_file(folder, **fields):
    folder.mkdir(parents=True, exist_ok=True)
    data = {"pid": os.getpid(), "host": socket.gethostname(), "started": "2026-01-01T00:00:00",
            "command": "ringsuite study x.toml", "proc_start": ""}
    data.update(fields)
    (folder / LOCK_NAME).write_text(json.dumps(data))
    return read_holder(folder / LOCK_NAME)


def test_stale_locks_dead_pid_reused_pid_and_garbage(tmp_path):
    assert not holder_alive(_lock_file(tmp_path / "a", pid=_dead_pid()))
    with FolderLock(tmp_path / "a"):
        assert read_holder(tmp_path / "a" / LOCK_NAME).pid == os.getpid()
    assert not (tmp_path / "a" / LOCK_NAME).exists()
    # our pid, but a process that started at another time: the pid was reused
    assert not holder_alive(_lock_file(tmp_path / "b", proc_start="1"))
    lock = FolderLock(tmp_path / "b")
    lock.acquire()
    assert read_holder(tmp_path / "b" / LOCK_NAME).proc_start not in ("", "1")
    lock.release()
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / LOCK_NAME).write_text("{not json")
    with FolderLock(tmp_path / "c"):
        pass


def test_a_holder_on_another_host_or_alive_here_is_respected(tmp_path):
    held = _lock_file(tmp_path / "a", host="elsewhere.example", pid=1)
    assert holder_alive(held)
    with pytest.raises(RingsuiteError, match=r"pid 1 on host 'elsewhere\.example'"):
        FolderLock(tmp_path / "a").acquire()
    parent = _lock_file(tmp_path / "b", pid=os.getppid())   # alive, on this host
    assert holder_alive(parent)
    with pytest.raises(RingsuiteError, match=r"ringsuite study x\.toml"):
        run_study(_write(tmp_path), tmp_path / "b", jobs=1, progress=False)


def test_lock_is_reentrant_and_released_on_error(tmp_path):
    out = tmp_path / "r"
    with FolderLock(out):
        run_study(_write(tmp_path), out, jobs=1, progress=False)     # same process: fine
        assert (out / LOCK_NAME).exists()
    assert not (out / LOCK_NAME).exists()
    bad = _write(tmp_path).read_text().replace("[1.0, 2.0, 3.0, 4.0]", "[13.0]")
    with pytest.raises(RingsuiteError, match="unlucky"):
        run_study(_write(tmp_path, bad), out, jobs=1, progress=False)
    assert not (out / LOCK_NAME).exists()
