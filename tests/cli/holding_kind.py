"""A case kind for the Ctrl-C tests of ``ringsuite study``: its cases from ``x = 2`` on
hold the GIL in one C call (the C library's ``sleep`` through ``ctypes.PyDLL``) for
``RINGSUITE_TEST_HOLD`` seconds with SIGINT blocked in their thread, as rslab's analysis
or a factorisation holds a case's thread: a signal does not cut the call short (a plain
``sleep`` in the main thread returns at the first signal). The hold is read from the
environment so that a re-run without it has the same cache keys. Importable by pool
workers (the case function is sent by reference)."""

from __future__ import annotations

import ctypes
import os
import signal
import sys

from ringsuite.study.registry import Param, register_case_kind
from ringsuite.study.runner import CaseResult

#: The environment variable of the hold [s] (whole seconds; none when unset).
HOLD_ENV = "RINGSUITE_TEST_HOLD"

#: The environment variable of a file each holding case writes its pid to, before it holds.
MARK_ENV = "RINGSUITE_TEST_HOLD_MARK"


def holding_case(params: dict) -> CaseResult:
    """y = x²; from x = 2 on, first a GIL-holding C call of ``RINGSUITE_TEST_HOLD`` s."""
    seconds = int(os.environ.get(HOLD_ENV, "0"))
    if seconds and params["x"] >= 2.0:
        print(f"holding {os.getpid()}", file=sys.stderr, flush=True)
        if os.environ.get(MARK_ENV):
            with open(os.environ[MARK_ENV], "a") as f:
                f.write(f"{os.getpid()}\n")
        blocked = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
        try:
            ctypes.PyDLL(None).sleep(seconds)
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
    return CaseResult(attrs={"y": (params["x"] ** 2, "m^2")})


register_case_kind("test_holding", holding_case, {"x": Param("float", "m")}, replace=True)

STUDY = """\
[study]
name = "hold"
kind = "test_holding"
[sweep]
x = ["1m", "2m", "3m", "4m"]
"""
