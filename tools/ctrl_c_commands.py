"""Numbers quoted in docs/resources.md, "Ctrl-C on every long command": a SIGINT sent to a
running ``ringsuite`` command, the seconds to its exit, its status, its stderr's last
lines, the processes of its session left alive and the files left in a folder.

    OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 python tools/ctrl_c_commands.py \
        --to group --after "computing" --delay 3 --watch OUT -- study FILE --out OUT

Also: the seconds to the first stderr line, the longest stretch without one before the
signal, and how many lines carry an ETA (a command that ends before the signal reports
these alone). ``--to group`` sends the SIGINT to the command's process group (what a
terminal's Ctrl-C does: its pool workers and children get it too), ``--to parent`` to the
command's process alone. ``--after TEXT``: wait for a stderr line containing TEXT (default:
the first line), then ``--delay`` seconds (``--at S``: S seconds after the start). The
command runs in a session of its own, SIGINT at its default.
"""

from __future__ import annotations

import argparse
import itertools
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path


def _session_members(sid: int) -> list[tuple[int, str]]:
    """(pid, command line) of every live process of session ``sid``."""
    found = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            stat = (d / "stat").read_text()
            fields = stat.rsplit(")", 1)[1].split()
            if int(fields[3]) == sid and fields[0] != "Z":
                cmd = (d / "cmdline").read_bytes().replace(b"\0", b" ").decode()[:120]
                found.append((int(d.name), cmd))
        except (OSError, IndexError, ValueError):
            continue
    return found


def _files(folder: str | None) -> list[str]:
    if not folder or not os.path.exists(folder):
        return []
    root = Path(folder)
    return sorted(str(p.relative_to(root)) for p in root.rglob("*"))


def _stamped(stream, lines: list, t_start: float) -> None:
    """Append (seconds since the start, line) for every line of ``stream``."""
    for line in stream:
        lines.append((time.perf_counter() - t_start, line.rstrip("\n")))


def _silences(stamps: list[float], t0: float, t1: float) -> float:
    """The longest stretch without a line between ``t0`` and ``t1`` [s]."""
    times = [t0, *[t for t in stamps if t0 <= t <= t1], t1]
    return max(b - a for a, b in itertools.pairwise(times))


def measure(argv: list[str], to: str, after: str, delay: float, watch: str | None,
            timeout: float, at: float | None = None) -> dict:
    """Run ``ringsuite argv``, interrupt it, and say what happened."""
    p = subprocess.Popen([sys.executable, "-m", "ringsuite", *argv], stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True, start_new_session=True,
                         env={**os.environ, "PYTHONUNBUFFERED": "1"},
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    t_start = time.perf_counter()
    lines: list = []
    reader = threading.Thread(target=_stamped, args=(p.stderr, lines, t_start), daemon=True)
    reader.start()
    while at is None and not any(after in ln for _, ln in lines) and p.poll() is None:
        time.sleep(0.02)
    t_signal = (time.perf_counter() if at is None else t_start + at) + delay
    while p.poll() is None and time.perf_counter() < t_signal:
        time.sleep(0.01)
    if p.poll() is not None:
        t_end = time.perf_counter() - t_start
        reader.join(5)
        return {"argv": argv, "error": "ended before the signal", "status": p.returncode,
                "seconds": round(t_end, 2),
                "first_line_s": round(lines[0][0], 2) if lines else None,
                "longest_silence_s": round(_silences([t for t, _ in lines], 0.0, t_end), 2),
                "eta_lines": sum(" ETA " in ln for _, ln in lines),
                "stderr": [f"{t:7.2f} {ln}" for t, ln in lines]}
    before = _session_members(p.pid)
    t0 = time.perf_counter()
    if to == "group":
        os.killpg(p.pid, signal.SIGINT)
    else:
        os.kill(p.pid, signal.SIGINT)
    try:
        status = p.wait(timeout=timeout)
        seconds = time.perf_counter() - t0
    except subprocess.TimeoutExpired:
        status, seconds = None, None
    time.sleep(1.0)
    left = _session_members(p.pid)
    if status is None or left:
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
    reader.join(5)
    stamps = [t for t, _ in lines]
    t_signal = t0 - t_start
    return {"argv": argv, "to": to, "signal_at_s": round(t_signal, 2),
            "exit_s": None if seconds is None else round(seconds, 2), "status": status,
            "processes_before": len(before), "left": left, "files": _files(watch),
            "first_line_s": round(stamps[0], 2) if stamps else None,
            "longest_silence_before_signal_s": round(_silences(stamps, 0.0, t_signal), 2),
            "eta_lines": sum(" ETA " in ln for _, ln in lines),
            "after_signal": [ln for t, ln in lines if t >= t_signal],
            "last_before": [ln for t, ln in lines if t < t_signal][-3:],
            "tracebacks": sum("Traceback" in ln for _, ln in lines)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--to", choices=("group", "parent"), default="group")
    ap.add_argument("--after", default="", help="stderr text to wait for")
    ap.add_argument("--delay", type=float, default=1.0)
    ap.add_argument("--at", type=float, default=None,
                    help="signal this many seconds after the start (+ --delay), whatever "
                         "the command printed")
    ap.add_argument("--watch", default=None, help="a folder whose files to list after")
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("argv", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    argv = a.argv[1:] if a.argv[:1] == ["--"] else a.argv
    print(json.dumps(measure(argv, a.to, a.after, a.delay, a.watch, a.timeout, a.at), indent=1))


if __name__ == "__main__":
    main()
