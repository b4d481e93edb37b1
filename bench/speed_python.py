#!/usr/bin/env python3
"""Speed from Python: optcorner's ``Detector.detect`` against OpenCV's
``cv2.goodFeaturesToTrack`` on the same arrays in the same run, at 640x480
and 1920x1080, and the Python overhead per call.

The overhead is, call by call, the time of the steps of
``det.detect(image)`` minus the time the library's own
``detect_with_thresholds`` took inside them (measured in Rust by the
binding's ``detect_timed``): argument checks, the pixel copy, the
GIL hand-off and building the structured array. The goal is under 5% of
the detect time at 640x480.

    pip install ./python opencv-python-headless
    python bench/speed_python.py [--backend gpu|reference] [--repeats N]

Not part of CI: timings depend on the machine (lavapipe runs the shaders
on the CPU).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import optcorner


def scene(height: int, width: int, seed: int = 0) -> np.ndarray:
    """A grey uint8 image of random bright and dark rectangles on noise."""
    rng = np.random.default_rng(seed)
    image = np.full((height, width), 90.0)
    for _ in range(max(8, height * width // 20000)):
        y0, x0 = rng.integers(0, height - 20), rng.integers(0, width - 20)
        h, w = rng.integers(10, max(11, height // 6)), rng.integers(10, max(11, width // 6))
        image[y0 : y0 + h, x0 : x0 + w] = rng.uniform(0, 255)
    image += rng.normal(0, 3, image.shape)
    return np.clip(np.rint(image), 0, 255).astype(np.uint8)


def median_seconds(f, repeats: int) -> float:
    f()  # warm-up (pipelines, buffers sized for this image)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--backend", default="gpu", choices=["gpu", "reference"])
    parser.add_argument("--repeats", type=int, default=10)
    args = parser.parse_args()

    try:
        import cv2
    except ImportError:
        cv2 = None
        print("cv2 not installed (pip install opencv-python-headless): optcorner only")

    det = optcorner.Detector(args.backend)
    print(f"optcorner {optcorner.__version__}, backend {args.backend}, median of {args.repeats}")
    print(
        f"{'size':>10} {'corners':>8} {'detect ms':>10} {'in Rust ms':>10} {'overhead':>14}"
        f" {'cv2 ms':>8} {'cv2 corners':>11} {'optcorner/cv2':>13}"
    )
    for width, height in [(640, 480), (1920, 1080)]:
        image = scene(height, width)
        total = median_seconds(lambda: det.detect(image), args.repeats)
        # Paired per call, so that machine noise between calls cancels:
        # the same steps as det.detect, with the library's time inside.
        inner_times, overheads = [], []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            records, _, inner = det._raw.detect_timed(optcorner._as_image(image))
            records.view(optcorner.CORNER_DTYPE)
            outer = time.perf_counter() - t0
            inner_times.append(inner)
            overheads.append(outer - inner)
        inner = statistics.median(inner_times)
        overhead = statistics.median(overheads)
        n = len(det.detect(image))
        line = (
            f"{width}x{height:<4} {n:>8} {total * 1e3:>10.2f} {inner * 1e3:>10.2f}"
            f" {overhead * 1e6:>7.0f} us {overhead / total:>4.1%}"
        )
        if cv2 is not None:
            # OpenCV's defaults for tracking: all corners over 1% of the best,
            # 3 px apart, Shi-Tomasi on a 3x3 block.
            gftt = lambda: cv2.goodFeaturesToTrack(image, maxCorners=0, qualityLevel=0.01, minDistance=3)
            cv = median_seconds(gftt, args.repeats)
            found = gftt()
            m = 0 if found is None else len(found)
            line += f" {cv * 1e3:>8.2f} {m:>11} {total / cv:>12.1f}x"
        print(line)


if __name__ == "__main__":
    main()
