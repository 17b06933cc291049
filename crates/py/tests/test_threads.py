"""Stepping releases the GIL: two sheets in two Python threads progress at the same time,
and running in threads does not change the results."""

from __future__ import annotations

import threading
import time
from typing import List

import shellfold


def sheet() -> shellfold.Sheet:
    s = shellfold.Sheet.rectangle(0.15, 0.15, "kami", edge_length=0.01, dt=0.01)
    s.pin(region=((0.0, 0.0), (0.15, 0.02)))
    s.fold("left-mid", "right-mid", 170, 10.0)
    return s


def test_two_sheets_step_concurrently() -> None:
    """While thread A is inside one long `step(n)` call, thread B completes many short
    `step()` calls on its own sheet. If `step` held the GIL, B could not run any Python
    (and so finish no call) between A entering and leaving its call."""
    a, b = sheet(), sheet()
    b.step(1)  # warm-up: B's first step builds its solver
    t0 = time.perf_counter()
    b.step(1)
    one_step = time.perf_counter() - t0
    # A's call lasts about 40 of B's steps when running alone.
    n_a = 40
    a.step(1)
    a_started = threading.Event()
    a_interval: List[float] = []
    b_done: List[float] = []
    failures: List[BaseException] = []

    def run_a() -> None:
        try:
            a_started.set()
            t = time.perf_counter()
            a.step(n_a)
            a_interval.extend([t, time.perf_counter()])
        except BaseException as e:  # noqa: BLE001 - reported below
            failures.append(e)

    def run_b() -> None:
        try:
            a_started.wait()
            while not a_interval:
                b.step(1)
                b_done.append(time.perf_counter())
        except BaseException as e:  # noqa: BLE001 - reported below
            failures.append(e)

    ta, tb = threading.Thread(target=run_a), threading.Thread(target=run_b)
    tb.start()
    ta.start()
    ta.join(timeout=600)
    tb.join(timeout=600)
    assert not failures, failures
    start, end = a_interval
    inside = [t for t in b_done if start < t < end]
    # With the GIL released B finishes dozens of steps while A runs (about n_a with two
    # free cores, about n_a / 2 when they share one); holding it, B would finish at most the
    # one step it may have been in when A's call began.
    assert len(inside) >= 5, (len(inside), end - start, one_step)
    assert a.time > 0.4 and b.time > 0.05


def test_threads_do_not_change_results() -> None:
    ref = sheet()
    ref.step(30)
    sheets = [sheet(), sheet()]
    threads = [threading.Thread(target=s.step, args=(30,)) for s in sheets]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for s in sheets:
        assert s.positions.tobytes() == ref.positions.tobytes()


def test_one_sheet_from_two_threads_is_refused_not_corrupted() -> None:
    """A sheet is used by one thread at a time: a second thread that calls into it while it
    steps gets a RuntimeError (pyo3's borrow check), never a data race."""
    s = sheet()
    s.step(1)
    errors: List[BaseException] = []
    started = threading.Event()

    def long_run() -> None:
        started.set()
        s.step(60)

    t = threading.Thread(target=long_run)
    t.start()
    started.wait()
    deadline = time.perf_counter() + 30
    while t.is_alive() and time.perf_counter() < deadline:
        try:
            s.positions
        except RuntimeError as e:
            errors.append(e)
            break
        time.sleep(0.001)
    t.join()
    assert errors, "reading the sheet while another thread stepped it was never refused"
    assert "borrow" in str(errors[0]).lower()
    assert s.time > 0.5
