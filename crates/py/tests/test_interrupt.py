"""Ctrl-C during a long step raises KeyboardInterrupt promptly, with the last whole step's
state (the loop runs without the GIL and polls for signals).

The child raises SIGINT in itself from a timer thread (`signal.raise_signal`, which every
platform has), half a second into the long step: the same C-level handler a terminal's Ctrl-C
reaches, with no need to signal another process."""

from __future__ import annotations

import subprocess
import sys

CHILD = r"""
import signal, sys, threading, time
import numpy as np
import shellfold

s = shellfold.Sheet.rectangle(0.15, 0.15, "kami", edge_length=0.01, dt=0.01)
s.fold("left-mid", "right-mid", 90, 100.0)
s.step(1)
print("stepping", flush=True)
threading.Timer(0.5, signal.raise_signal, (signal.SIGINT,)).start()
t0 = time.perf_counter()
try:
    s.step(100000)  # about an hour
except KeyboardInterrupt:
    ok = bool(np.isfinite(s.positions).all())
    print(f"interrupted after {time.perf_counter() - t0:.2f} s at t = {s.time:.2f} finite={ok}",
          flush=True)
    s.step(1)  # the sheet still works
    print("stepped again", flush=True)
"""


def test_ctrl_c_interrupts_a_long_step() -> None:
    p = subprocess.Popen(
        [sys.executable, "-c", CHILD], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        assert p.stdout is not None
        assert p.stdout.readline().strip() == "stepping"
        out, err = p.communicate(timeout=120)
    finally:
        p.kill()
        p.wait()
    assert p.returncode == 0, err
    line, again = out.strip().splitlines()
    assert line.startswith("interrupted after ") and line.endswith("finite=True"), line
    assert float(line.split()[2]) < 60  # long before the hour the call asked for
    assert again == "stepped again"
