#!/usr/bin/env python3
"""Speed against OpenCV, in one run on the same images, as ratios.

For each size (640x480, 1920x1080, 3840x2160 by default) it writes a folder
of grey PNGs made from scikit-image's photographs and times:

- the whole job, one process over the folder, images to JSON files:
  ``optcorner detect DIR --out OUT`` against a Python script doing
  ``cv2.imread`` + ``cv2.goodFeaturesToTrack(img, 1000, 0.01, 10)`` (or
  ``cv2.cornerHarris(img, 2, 3, 0.04)`` and its local maxima above 1% of
  the maximum) + ``json.dump`` per image;
- detect only: optcorner's per-image detect time as the CLI reports it
  with ``-v`` (the library call, without decoding or writing; the median
  over the folder, so the first image's buffer set-up does not count)
  against the same OpenCV calls on the same decoded arrays.

- one image, whole process: ``optcorner detect one.png --out OUT`` against
  the Python script on a folder of that one image (interpreter start and
  ``import cv2`` included), the median of ``--repeats`` runs of each,
  interleaved, at ``--one-image`` (512x512 by default).

``--baseline CLI`` times a second optcorner binary (an earlier build, say)
in the same run, on the same images, as extra rows.

Ratios above 1 mean optcorner is slower. Both sides run on this machine's
CPU cores when the adapter is lavapipe; the adapter is printed.

    cargo build --release
    pip install opencv-python-headless scikit-image
    python bench/speed.py [--count 10] [--sizes 640x480,1920x1080,3840x2160]
                          [--one-image 512x512] [--repeats 7] [--baseline OLD_CLI]

Not part of CI: timings depend on the machine and its load.
"""

from __future__ import annotations

import argparse
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import cv2
import numpy as np
import skimage.data

PHOTOS = ("astronaut", "camera", "coffee", "chelsea", "rocket", "brick")

PEER_SCRIPT = r"""
import json, sys, pathlib
import cv2, numpy as np
src, out, kind = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), sys.argv[3]
for path in sorted(src.glob("*.png")):
    img = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
    if kind == "gftt":
        pts = cv2.goodFeaturesToTrack(img, 1000, 0.01, 10)
        pts = [] if pts is None else pts.reshape(-1, 2).tolist()
    else:
        r = cv2.cornerHarris(np.float32(img), 2, 3, 0.04)
        peaks = (r == cv2.dilate(r, None)) & (r > 0.01 * r.max())
        pts = np.argwhere(peaks)[:, ::-1].tolist()
    with open(out / (path.stem + ".json"), "w") as f:
        json.dump({"image": str(path), "corners": pts}, f)
"""


def photo(name: str) -> np.ndarray:
    image = getattr(skimage.data, name)()
    if image.ndim == 3:
        image = cv2.cvtColor(image[..., :3], cv2.COLOR_RGB2GRAY)
    return image


def make_folder(root: Path, width: int, height: int, count: int) -> Path:
    folder = root / f"{width}x{height}"
    folder.mkdir()
    for i in range(count):
        image = photo(PHOTOS[i % len(PHOTOS)])
        image = cv2.resize(image, (width, height), interpolation=cv2.INTER_AREA)
        if i >= len(PHOTOS):  # more images than photos: flip, so none repeats
            image = cv2.flip(image, i // len(PHOTOS) % 3 - 1)
        cv2.imwrite(str(folder / f"{i:03}.png"), image)
    return folder


def timed(command: list[str]) -> tuple[float, subprocess.CompletedProcess]:
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if done.returncode != 0:
        sys.exit(f"{' '.join(command)} failed ({done.returncode}):\n{done.stderr}")
    return seconds, done


def optcorner_job(cli: str, folder: Path, out: Path, backend: str) -> tuple[float, float]:
    """Whole-job seconds, and the median per-image detect seconds (-v)."""
    shutil.rmtree(out, ignore_errors=True)
    seconds, done = timed([cli, "detect", str(folder), "--out", str(out), "--backend", backend, "-v"])
    detects = [float(m) / 1000 for m in re.findall(r"detect ([0-9.]+) ms", done.stderr)]
    return seconds, statistics.median(detects)


def peer_job(folder: Path, out: Path, kind: str) -> float:
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir()
    seconds, _ = timed([sys.executable, "-c", PEER_SCRIPT, str(folder), str(out), kind])
    return seconds


def peer_detect(folder: Path, kind: str) -> float:
    """Median seconds of the OpenCV call alone, over the folder's images."""
    times = []
    for path in sorted(folder.glob("*.png")):
        img = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
        start = time.perf_counter()
        if kind == "gftt":
            cv2.goodFeaturesToTrack(img, 1000, 0.01, 10)
        else:
            r = cv2.cornerHarris(np.float32(img), 2, 3, 0.04)
            _ = (r == cv2.dilate(r, None)) & (r > 0.01 * r.max())
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def one_image(clis: list[tuple[str, str]], root: Path, size: str, repeats: int, backend: str):
    """Median whole-process seconds for one image: each CLI, then the peer."""
    width, height = map(int, size.split("x"))
    folder = root / "one"
    folder.mkdir()
    image = cv2.resize(photo(PHOTOS[0]), (width, height), interpolation=cv2.INTER_AREA)
    cv2.imwrite(str(folder / "000.png"), image)
    times = {name: [] for name, _ in clis}
    times["peer"] = []
    for _ in range(repeats):
        for name, cli in clis:
            out = root / "one-out"
            shutil.rmtree(out, ignore_errors=True)
            seconds, _ = timed([cli, "detect", str(folder / "000.png"), "--out", str(out), "--backend", backend])
            times[name].append(seconds)
        times["peer"].append(peer_job(folder, root / "one-peer", "gftt"))
    return {name: statistics.median(t) for name, t in times.items()}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--cli", default="target/release/optcorner")
    p.add_argument("--baseline", help="a second optcorner binary, timed in the same run")
    p.add_argument("--backend", default="gpu", choices=("gpu", "reference"))
    p.add_argument("--count", type=int, default=10, help="images per size [10]")
    p.add_argument("--sizes", default="640x480,1920x1080,3840x2160")
    p.add_argument("--one-image", default="512x512", help="size of the one-image run ['' skips it]")
    p.add_argument("--repeats", type=int, default=7, help="runs of the one-image job [7]")
    args = p.parse_args()
    info = subprocess.run([args.cli, "info"], capture_output=True, text=True)
    adapter = next((l for l in info.stdout.splitlines() if l.startswith("adapter:")), "no adapter")
    print(f"optcorner {args.backend} on: {adapter}")
    print(f"OpenCV {cv2.__version__}, {cv2.getNumThreads()} threads; {args.count} images per size\n")
    clis = [("optcorner", args.cli)] + ([("baseline", args.baseline)] if args.baseline else [])
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        for size in filter(None, args.sizes.split(",")):
            width, height = map(int, size.split("x"))
            folder = make_folder(root, width, height, args.count)
            runs = [(name, *optcorner_job(cli, folder, root / "out", args.backend)) for name, cli in clis]
            for kind in ("gftt", "harris"):
                peer = peer_job(folder, root / "peer", kind)
                peer_d = peer_detect(folder, kind)
                for name, job, detect in runs:
                    rows.append((size, name, kind, job, peer, detect, peer_d))
        single = one_image(clis, root, args.one_image, args.repeats, args.backend) if args.one_image else None
    if rows:
        print("| size | optcorner | peer | whole job optcorner s | peer s | ratio | detect optcorner ms | peer ms | ratio |")
        print("|---|---|---|---:|---:|---:|---:|---:|---:|")
    for size, name, kind, job, peer, detect, peer_d in rows:
        peer_name = "goodFeaturesToTrack" if kind == "gftt" else "cornerHarris"
        print(
            f"| {size} | {name} | {peer_name} | {job:.2f} | {peer:.2f} | {job / peer:.1f}× "
            f"| {detect * 1000:.1f} | {peer_d * 1000:.1f} | {detect / peer_d:.1f}× |"
        )
    if single:
        print(f"\nOne {args.one_image} image, whole process, median of {args.repeats}:")
        print("| optcorner | optcorner s | Python + OpenCV gftt s | ratio |")
        print("|---|---:|---:|---:|")
        for name, _ in clis:
            print(f"| {name} | {single[name]:.3f} | {single['peer']:.3f} | {single[name] / single['peer']:.2f}× |")


if __name__ == "__main__":
    main()
