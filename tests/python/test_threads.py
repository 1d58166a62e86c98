"""Threads: the GIL is released while the core computes, and results do not depend
on how many threads run them."""

import threading
import time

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
    _, poses, _ = spiral
    many = np.tile(poses, (4, 1))
    span = {}

    def work():
        span["start"] = time.perf_counter()
        cablestab.evaluate(None, many, threads=1)
        span["end"] = time.perf_counter()

    worker = threading.Thread(target=work)
    ticks = []
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    worker.join()
    inside = [t for t in ticks if span["start"] < t < span["end"]]
    # Held GIL: this thread could not run at all between start and end.
    assert span["end"] - span["start"] > 0.05
    assert len(inside) >= 5, (len(inside), span)
