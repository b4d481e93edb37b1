"""Threads, the GIL, a missing adapter, and that no panic reaches Python."""

from __future__ import annotations

import os
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import optcorner
from conftest import scene


def test_threads_share_one_detector(backend):
    det = optcorner.Detector(backend)
    images = [scene(seed=s) for s in range(6)]
    want = [det.detect(a) for a in images]
    with ThreadPoolExecutor(4) as pool:
        got = list(pool.map(det.detect, images * 2))
    for g, w in zip(got, want * 2):
        np.testing.assert_array_equal(g, w)


def test_the_gil_is_released_during_detection():
    # While one thread detects on a large image, another keeps running
    # Python: it would be stopped for the whole detection if the GIL were held.
    det = optcorner.Detector("reference")
    for tiles in (4, 8, 16):
        image = np.tile(scene(), (tiles, tiles))
        start = time.perf_counter()
        det.detect(image)
        if time.perf_counter() - start > 0.1:
            break

    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.002)

    ticker = threading.Thread(target=tick)
    ticker.start()
    try:
        time.sleep(0.01)
        t0 = time.perf_counter()
        det.detect(image)
        t1 = time.perf_counter()
    finally:
        done.set()
        ticker.join()
    during = [t for t in ticks if t0 <= t <= t1]
    # Ticks every few ms throughout; holding the GIL would give none at all.
    assert len(during) >= 3, (len(during), t1 - t0)


NO_ADAPTER = """
import optcorner
try:
    optcorner.Detector("gpu")
except optcorner.NoAdapterError as e:
    assert isinstance(e, RuntimeError)
    print("NO ADAPTER:", e)
else:
    print("ADAPTER FOUND")
det = optcorner.Detector("reference")
print("REFERENCE OK")
"""


def test_no_adapter_raises_no_adapter_error():
    env = dict(os.environ)
    env["VK_ICD_FILENAMES"] = "/nonexistent/no_driver.json"
    env["VK_DRIVER_FILES"] = "/nonexistent/no_driver.json"
    out = subprocess.run(
        [sys.executable, "-c", NO_ADAPTER], env=env, capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 0, out.stderr
    if "ADAPTER FOUND" in out.stdout:
        pytest.skip("an adapter is found even without a Vulkan driver (another API)")
    assert "NO ADAPTER:" in out.stdout, out.stdout + out.stderr
    message = out.stdout.split("NO ADAPTER:", 1)[1].split("REFERENCE OK", 1)[0].strip()
    assert "mesa-vulkan-drivers" in message
    assert "REFERENCE OK" in out.stdout
    # In Python's words (issue 30): the keyword, not Rust's enum or the
    # CLI's flag, and only the graphics APIs this host's build can use.
    assert message.endswith('backend="reference" needs no GPU'), message
    assert "Backend::Reference" not in message and "--backend" not in message, message
    assert "not compiled in" not in message, message
    if sys.platform.startswith("linux"):
        assert "vulkan" in message, message
        assert "metal" not in message and "dx12" not in message, message


def test_no_adapter_error_is_exported():
    assert issubclass(optcorner.NoAdapterError, RuntimeError)
    assert optcorner.NoAdapterError.__module__.startswith("optcorner")
    assert "mesa-vulkan-drivers" in (optcorner.NoAdapterError.__doc__ or "")


def test_huge_values_and_odd_sizes_never_panic(backend):
    # Inputs at the edges of what is valid either give corners or raise a
    # Python exception; a Rust panic would arrive as PanicException, which
    # is not an Exception subclass and would fail this test.
    det = optcorner.Detector(backend)
    rng = np.random.default_rng(0)
    cases = [
        np.full((3, 3), np.finfo(np.float32).max, np.float32),
        np.full((5, 9), -np.inf, np.float32),
        rng.normal(0, 1e30, (33, 17)).astype(np.float32),
        np.full((2, 200), 65535, np.uint16),
        rng.integers(0, 256, (1, 300), dtype=np.uint8),
    ]
    for image in cases:
        try:
            det.detect(image)
        except Exception:
            pass


def test_typed_package():
    from pathlib import Path

    package = Path(optcorner.__file__).parent
    assert (package / "py.typed").exists()
    assert (package / "__init__.pyi").exists()
