"""Threads: the GIL is released while the core computes, and results do not depend
on how many threads run them."""

import functools
import gc
import operator
import threading

import numpy as np

import cablestab


def test_threads_give_the_same_bits(spiral):
    _, poses, _ = spiral
    serial = cablestab.evaluate(None, poses, threads=1)
    parallel = cablestab.evaluate(None, poses)
    for name in serial:
        assert np.array_equal(serial[name], parallel[name]), name


def test_concurrent_calls_from_python_threads(spiral):
    _, poses, _ = spiral
    expected = cablestab.evaluate(None, poses)
    results = [None] * 4
    errors = []

    def work(k):
        try:
            robot = cablestab.Robot() if k % 2 else None
            results[k] = cablestab.evaluate(robot, poses, threads=1)
        except Exception as error:  # pragma: no cover - reported below
            errors.append(error)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for result in results:
        for name in expected:
            assert np.array_equal(result[name], expected[name]), name


def test_the_gil_is_released_during_evaluate(spiral):
    """While one thread is inside `evaluate`, another runs Python code: shown by the
    order of marks in a list, not by a clock.

    The worker's marks and calls run back to back in C (`list(map(operator.call, ..))`
    over `functools.partial` objects and `list.append` executes no Python bytecode), so
    a thread switch can happen between its first mark and its last only where a call
    releases the GIL. The main thread spins until it sees the first mark, then adds its
    own: before the worker's last mark if `evaluate` let it run, after it otherwise.
    The garbage collector is off, so that no finaliser runs Python code in between."""
    _, poses, _ = spiral
    log = []
    evaluate = functools.partial(cablestab.evaluate, None, poses, threads=1)
    calls = [functools.partial(log.append, "start")]
    for k in range(8):
        calls += [evaluate, functools.partial(log.append, k)]
    calls.append(functools.partial(log.append, "done"))
    worker = threading.Thread(target=list, args=(map(operator.call, calls),))
    collecting = gc.isenabled()
    gc.disable()
    try:
        worker.start()
        while not log:
            pass
        log.append("main")
        worker.join()
    finally:
        if collecting:
            gc.enable()
    assert log[0] == "start", log
    # Held GIL: the main thread could not run between "start" and "done".
    assert log.index("main") < log.index("done"), log
