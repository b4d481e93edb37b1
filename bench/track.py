#!/usr/bin/env python3
"""Tracking benchmark: features picked in frame 0 of synthetic camera
sequences made from photographs, tracked with OpenCV's pyramidal
Lucas-Kanade, scored against the exact homography.

Each sequence is one photo (scikit-image's, grey: Rec. 709 luma) seen by a
camera moving on a smooth homography path: frame t is the photo warped by
H_t (bicubic, mirrored beyond its border), plus Gaussian sensor noise and a
slow brightness drift, rounded to 8 bits; frames 0..T (T = 30 by default).
A feature q of frame 0 is at H_t H_0^-1 q in frame t. Every detector is asked
for N features (300) in frame 0; they are tracked frame to frame with
``cv2.calcOpticalFlowPyrLK`` (21x21 window, 3 pyramid levels) and a
forward-backward check (a track is dropped where LK fails, or where
tracking back lands more than 1 px from where it started); a track is
correct when it lives to frame T within 2 px of the truth.

Per detector and photo: features given (mean over the photo's sequences),
correct tracks at frame T as a share of N, the same counting only correct
tracks that start 10 px or more from each other (a greedy pass in the
detector's order: near-copies of one track count once), and the median
end-point error of the correct tracks (px, pooled).

Splits, fixed: ``tuning`` is brick, rocket, coins, moon, page,
immunohistochemistry and clock, seeds 1000 + 10 i + s; ``held-out`` is
camera, astronaut, coffee, chelsea, grass, gravel and text (the photos
issue 27 measured), seeds 2000 + 10 i + s (i the photo's place in its
list, s = 0..S-1, S = 3 sequences a photo). Choose knobs on ``tuning``;
report ``held-out``.

    pip install opencv-python-headless scikit-image numpy ./python
    python bench/track.py [--split held-out|tuning] [--backend gpu|reference]
        [--variant NAME:KNOB=VALUE,KNOB=VALUE ...] [--greedy-spacing PX]
        [--json OUT.json]

Peers in the same run: ``cv2.goodFeaturesToTrack(img, N, 0.01, 10)``, the
same followed by ``cv2.cornerSubPix`` (5x5 half-window), optcorner's
``Detector(max_corners=N)`` (defaults) and
``optcorner.good_features_to_track(img, N, 0.01, 10)``; each ``--variant``
adds ``Detector(max_corners=N, KNOB=VALUE, ...)``, and ``--greedy-spacing``
optcorner's whole list spaced by OpenCV's minDistance rule.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time
from typing import Callable, Dict, List, Tuple

import cv2
import numpy as np
import skimage.data

import optcorner

SPLITS = {
    "tuning": (
        1000,
        ["brick", "rocket", "coins", "moon", "page", "immunohistochemistry", "clock"],
    ),
    "held-out": (2000, ["camera", "astronaut", "coffee", "chelsea", "grass", "gravel", "text"]),
}

LK = dict(
    winSize=(21, 21),
    maxLevel=3,
    criteria=(cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 30, 0.01),
)
FB_PX = 1.0
CORRECT_PX = 2.0
SPACING_PX = 10.0
# A feature is in view when its truth stays this far inside the frame in
# every frame: LK's window (21 px) whole on the picture.
IN_VIEW_MARGIN_PX = 10.0


def spaced(points: np.ndarray) -> int:
    """How many of the points (in list order) a greedy pass keeps with none
    closer than SPACING_PX to one kept before it: correct tracks that are
    not near-copies of each other."""
    kept: List[np.ndarray] = []
    for p in points:
        if all(np.hypot(*(p - k)) >= SPACING_PX for k in kept):
            kept.append(p)
    return len(kept)


def photo(name: str) -> np.ndarray:
    """The photo as float32 grey 0-255 (Rec. 709 luma, alpha ignored)."""
    image = getattr(skimage.data, name)().astype(np.float64)
    if image.ndim == 3:
        image = image[..., :3] @ np.array([0.2126, 0.7152, 0.0722])
    return image.astype(np.float32)


def camera_path(rng: np.random.Generator, width: int, height: int, frames: int) -> List[np.ndarray]:
    """H_0..H_{frames-1}: about the image centre, a rotation, a scale, a
    slight perspective and a translation, each a drift along the sequence
    plus a slow wobble (one sine of random phase and period)."""

    def curve(total: float, wobble: float) -> Callable[[float], float]:
        a = rng.uniform(-total, total)
        b = rng.uniform(0, wobble)
        f = rng.uniform(0.5, 1.5)
        phase = rng.uniform(0, 2 * math.pi)
        return lambda u: a * u + b * math.sin(2 * math.pi * f * u + phase)

    side = max(width, height)
    tx, ty = curve(25, 5), curve(25, 5)
    angle = curve(math.radians(20), math.radians(3))
    log_scale = curve(0.25, 0.03)
    px, py = (curve(2e-4 * 512 / side, 3e-5 * 512 / side) for _ in range(2))
    cx, cy = (width - 1) / 2, (height - 1) / 2
    to_centre = np.array([[1, 0, -cx], [0, 1, -cy], [0, 0, 1]], np.float64)
    path = []
    for t in range(frames):
        u = t / max(frames - 1, 1)
        s, th = math.exp(log_scale(u)), angle(u)
        rotate = np.array(
            [
                [s * math.cos(th), -s * math.sin(th), 0],
                [s * math.sin(th), s * math.cos(th), 0],
                [0, 0, 1],
            ]
        )
        perspective = np.array([[1, 0, 0], [0, 1, 0], [px(u), py(u), 1]])
        back = np.array([[1, 0, cx + tx(u)], [0, 1, cy + ty(u)], [0, 0, 1]])
        h = back @ rotate @ perspective @ to_centre
        path.append(h / h[2, 2])
    return path


def sequence(
    world: np.ndarray, seed: int, frames: int
) -> Tuple[List[np.ndarray], List[np.ndarray]]:
    """The frames (uint8) and, per frame, the homography from frame 0's
    pixel coordinates to that frame's."""
    rng = np.random.default_rng(seed)
    height, width = world.shape
    path = camera_path(rng, width, height, frames)
    sigma = rng.uniform(2.0, 5.0)
    gain_end, offset_end = rng.uniform(-0.15, 0.15), rng.uniform(-10, 10)
    images = []
    for t, h in enumerate(path):
        u = t / max(frames - 1, 1)
        warped = cv2.warpPerspective(
            world, h, (width, height), flags=cv2.INTER_CUBIC, borderMode=cv2.BORDER_REFLECT_101
        ).astype(np.float64)
        warped = warped * (1 + gain_end * u) + offset_end * u + rng.normal(0, sigma, warped.shape)
        images.append(np.clip(np.rint(warped), 0, 255).astype(np.uint8))
    from_first = np.linalg.inv(path[0])
    return images, [h @ from_first for h in path]


def apply(h: np.ndarray, points: np.ndarray) -> np.ndarray:
    p = np.concatenate([points, np.ones((len(points), 1))], axis=1) @ h.T
    return p[:, :2] / p[:, 2:3]


def track(images: List[np.ndarray], features: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """Positions in the last frame and which tracks lived (LK status and
    the forward-backward check at every step)."""
    points = features.reshape(-1, 1, 2).astype(np.float32)
    alive = np.ones(len(points), bool)
    if len(points) == 0:
        return points.reshape(-1, 2), alive
    for previous, current in zip(images, images[1:]):
        forward, status, _ = cv2.calcOpticalFlowPyrLK(previous, current, points, None, **LK)
        backward, status_back, _ = cv2.calcOpticalFlowPyrLK(current, previous, forward, None, **LK)
        fb = np.linalg.norm((backward - points).reshape(-1, 2), axis=1)
        alive &= (status.ravel() == 1) & (status_back.ravel() == 1) & (fb <= FB_PX)
        points = np.where(alive[:, None, None], forward, points)
    return points.reshape(-1, 2), alive


def correct_tracks(
    images: List[np.ndarray], truth: List[np.ndarray], features: np.ndarray
) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The features tracked through the frames: which are correct (alive at
    the last frame, within CORRECT_PX of the truth), which lived, and each
    one's end-point error."""
    end, alive = track(images, features)
    if len(features) == 0:
        return alive, alive, np.zeros(0)
    error = np.linalg.norm(end - apply(truth[-1], features), axis=1)
    return alive & (error <= CORRECT_PX), alive, error


def in_view(truth: List[np.ndarray], features: np.ndarray, width: int, height: int) -> np.ndarray:
    """Which features stay in view (IN_VIEW_MARGIN_PX inside the frame) in
    every frame: the others leave the picture, where no detector's feature
    can be tracked."""
    inside = np.ones(len(features), bool)
    m = IN_VIEW_MARGIN_PX
    for h in truth:
        p = apply(h, features) if len(features) else np.zeros((0, 2))
        inside &= (p[:, 0] >= m) & (p[:, 0] < width - m) & (p[:, 1] >= m) & (p[:, 1] < height - m)
    return inside


def greedy_spacing(points: np.ndarray, distance: float, limit: int) -> np.ndarray:
    """OpenCV's minDistance rule on a list sorted strongest first: a point is
    kept unless one kept before it lies closer than ``distance``; the first
    ``limit`` kept."""
    cells: Dict[Tuple[int, int], List[np.ndarray]] = {}
    kept = []
    for p in points:
        cx, cy = int(p[0] // distance), int(p[1] // distance)
        near = (
            q for dx in (-1, 0, 1) for dy in (-1, 0, 1) for q in cells.get((cx + dx, cy + dy), ())
        )
        if all(np.hypot(*(p - q)) >= distance for q in near):
            cells.setdefault((cx, cy), []).append(p)
            kept.append(p)
            if len(kept) == limit:
                break
    return np.array(kept, np.float32).reshape(-1, 2)


def detectors(
    n: int, backend: str, variants: List[Tuple[str, Dict[str, object]]], spacing: float = 0
):
    """(name, function of a uint8 image giving an (K, 2) float array)."""
    subpix = (cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT, 40, 0.001)

    def gftt(image: np.ndarray) -> np.ndarray:
        found = cv2.goodFeaturesToTrack(image, n, 0.01, 10)
        return np.zeros((0, 2), np.float32) if found is None else found.reshape(-1, 2)

    def gftt_subpix(image: np.ndarray) -> np.ndarray:
        found = cv2.goodFeaturesToTrack(image, n, 0.01, 10)
        if found is None:
            return np.zeros((0, 2), np.float32)
        return cv2.cornerSubPix(image, found, (5, 5), (-1, -1), subpix).reshape(-1, 2)

    def ours(**knobs):
        detector = optcorner.Detector(backend, max_corners=n, **knobs)
        return lambda image: optcorner.to_cv(detector.detect(image)).reshape(-1, 2)

    if hasattr(optcorner, "good_features_to_track"):
        gftt_name = f"optcorner good_features_to_track(img, {n}, 0.01, 10)"

        def ours_gftt(image: np.ndarray) -> np.ndarray:
            found = optcorner.good_features_to_track(image, n, 0.01, 10, backend=backend)
            return found.reshape(-1, 2)

    else:  # a package from before the function: its knobs, spelled out
        gftt_name = f"optcorner Detector(max_corners={n}, threshold_relative=0.01, nms_radius=10)"
        ours_gftt = ours(threshold_relative=0.01, nms_radius=10)

    table = [
        (f"cv2.goodFeaturesToTrack(img, {n}, 0.01, 10)", gftt),
        ("the same + cv2.cornerSubPix", gftt_subpix),
        (f"optcorner Detector(max_corners={n})", ours()),
        (gftt_name, ours_gftt),
    ]
    for name, knobs in variants:
        table.append((name, ours(**knobs)))
    if spacing > 0:
        everything = optcorner.Detector(backend, threshold_relative=0.01)

        def spaced_ours(image: np.ndarray) -> np.ndarray:
            found = optcorner.to_cv(everything.detect(image)).reshape(-1, 2)
            return greedy_spacing(found, spacing, n)

        table.append(
            (
                f"optcorner Detector(threshold_relative=0.01), then OpenCV's {spacing:g} px spacing, first {n}",
                spaced_ours,
            )
        )
    return table


def parse_variant(text: str) -> Tuple[str, Dict[str, object]]:
    """NAME:KNOB=VALUE,KNOB=VALUE (values as the CLI's flags take them)."""
    name, _, spec = text.partition(":")
    knobs = {}
    for item in filter(None, spec.split(",")):
        knob, _, value = item.partition("=")
        knobs[knob.strip()] = optcorner.parse_knob(knob.strip(), value.strip())
    label = ", ".join(f"{k}={v}" for k, v in knobs.items())
    return (name or f"optcorner Detector(max_corners=N, {label})"), knobs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--split", default="held-out", choices=sorted(SPLITS))
    parser.add_argument("--backend", default="gpu", choices=["gpu", "reference"])
    parser.add_argument("-n", "--features", type=int, default=300)
    parser.add_argument("--frames", type=int, default=30, help="T: frames after frame 0")
    parser.add_argument("--sequences", type=int, default=3, help="S: sequences per photo")
    parser.add_argument("--photos", help="comma-separated subset of the split's photos")
    parser.add_argument("--variant", action="append", default=[], type=parse_variant)
    parser.add_argument(
        "--greedy-spacing",
        type=float,
        default=0,
        metavar="PX",
        help="add optcorner's whole list (threshold_relative=0.01) spaced as OpenCV's minDistance "
        "spaces (a corner goes only where a kept, stronger one is closer than PX), first N",
    )
    parser.add_argument(
        "--in-view",
        action="store_true",
        help="also print, per detector and photo, the share of features that stay in view "
        "and the share of those that track correctly",
    )
    parser.add_argument("--json", help="write the per-sequence results here")
    args = parser.parse_args()

    base, names = SPLITS[args.split]
    if args.photos:
        wanted = args.photos.split(",")
        unknown = sorted(set(wanted) - set(names))
        if unknown:
            sys.exit(f"--photos: not in the {args.split} split: {', '.join(unknown)}")
        chosen = [(i, p) for i, p in enumerate(names) if p in wanted]
    else:
        chosen = list(enumerate(names))
    n = args.features
    table = detectors(n, args.backend, args.variant, args.greedy_spacing)
    print(
        f"# tracking, split {args.split}, N = {n}, T = {args.frames}, {args.sequences} sequences a photo, "
        f"backend {args.backend}, optcorner {optcorner.__version__} ({optcorner.__file__}), "
        f"OpenCV {cv2.__version__}",
        file=sys.stderr,
    )

    rows = []  # one per (photo, sequence, detector)
    for i, name in chosen:
        world = photo(name)
        for s in range(args.sequences):
            seed = base + 10 * i + s
            images, truth = sequence(world, seed, args.frames + 1)
            for detector, find in table:
                t0 = time.perf_counter()
                features = np.asarray(find(images[0]), np.float64).reshape(-1, 2)
                seconds = time.perf_counter() - t0
                correct, alive, error = correct_tracks(images, truth, features)
                viewed = in_view(truth, features, images[0].shape[1], images[0].shape[0])
                rows.append(
                    {
                        "photo": name,
                        "seed": seed,
                        "detector": detector,
                        "given": int(len(features)),
                        "alive": int(alive.sum()),
                        "correct": int(correct.sum()),
                        "correct_spaced": spaced(features[correct]),
                        "in_view": int(viewed.sum()),
                        "correct_in_view": int((correct & viewed).sum()),
                        "lost_in_view": int((viewed & ~alive).sum()),
                        "correct_errors": error[correct].tolist(),
                        "detect_seconds": seconds,
                    }
                )
            print(
                f"{name} seed {seed}: "
                + ", ".join(f"{r['given']}/{r['correct']}" for r in rows[-len(table) :]),
                file=sys.stderr,
            )

    if args.json:
        with open(args.json, "w") as f:
            json.dump({"split": args.split, "n": n, "frames": args.frames, "rows": rows}, f)
    print_tables(rows, [d for d, _ in table], [p for _, p in chosen], n, args)
    if args.in_view:
        print_in_view(rows, [d for d, _ in table], [p for _, p in chosen])


def print_tables(rows, detector_names, photos, n, args) -> None:
    def cell(selected):
        given = statistics.mean(r["given"] for r in selected)
        share = statistics.mean(r["correct"] / n for r in selected)
        errors = [e for r in selected for e in r["correct_errors"]]
        median = statistics.median(errors) if errors else float("nan")
        share_spaced = statistics.mean(r["correct_spaced"] / n for r in selected)
        return given, share, median, share_spaced

    print(
        f"\nHeld by split `{args.split}`, N = {n}, T = {args.frames} frames after frame 0, "
        f"{args.sequences} sequences a photo, backend `{args.backend}`. Each cell: features given "
        f"(mean) / correct tracks at frame T, share of N / the same counting only tracks that start "
        f"{SPACING_PX:g} px or more from each other (greedy, in the detector's order) / the median "
        f"end-point error of the correct tracks (px).\n"
    )
    print("| detector | " + " | ".join(photos) + " | overall |")
    print("|---|" + "---:|" * (len(photos) + 1))
    overall = {}
    for d in detector_names:
        cells = []
        for p in photos:
            g, s, m, sp = cell([r for r in rows if r["detector"] == d and r["photo"] == p])
            cells.append(f"{g:.0f} / {s:.2f} / {sp:.2f} / {m:.2f}")
        # Overall: the mean over photos of the per-photo means.
        per_photo = [
            cell([r for r in rows if r["detector"] == d and r["photo"] == p]) for p in photos
        ]
        g = statistics.mean(c[0] for c in per_photo)
        s = statistics.mean(c[1] for c in per_photo)
        sp = statistics.mean(c[3] for c in per_photo)
        pooled = [e for r in rows if r["detector"] == d for e in r["correct_errors"]]
        m = statistics.median(pooled) if pooled else float("nan")
        overall[d] = s
        print(f"| {d} | " + " | ".join(cells) + f" | {g:.0f} / {s:.3f} / {sp:.3f} / {m:.2f} |")
    reference = detector_names[0]
    print(f"\nCorrect tracks overall relative to `{reference}`:")
    for d in detector_names[1:]:
        worse = [
            p
            for p in photos
            if cell([r for r in rows if r["detector"] == d and r["photo"] == p])[1]
            < cell([r for r in rows if r["detector"] == reference and r["photo"] == p])[1]
        ]
        print(
            f"- {d}: {overall[d] / overall[reference]:.3f}x"
            + (
                f"; below it on {', '.join(worse)}"
                if worse
                else "; at least as many on every photo"
            )
        )


def print_in_view(rows, detector_names, photos) -> None:
    """Where the misses are: features that leave the picture, and those in
    view that LK still loses."""
    print(
        f"\nEach cell: share of the features given that stay {IN_VIEW_MARGIN_PX:g} px inside "
        "the frame in every frame / share of those that are correct tracks / share of those "
        "that LK or the forward-backward check lost (the rest of them drifted: alive, more than "
        f"{CORRECT_PX:g} px off at frame T); pooled over the photo's sequences, overall the mean "
        "of the photos' shares.\n"
    )
    print("| detector | " + " | ".join(photos) + " | overall |")
    print("|---|" + "---:|" * (len(photos) + 1))
    for d in detector_names:
        cells, shares = [], []
        for p in photos:
            selected = [r for r in rows if r["detector"] == d and r["photo"] == p]
            given = sum(r["given"] for r in selected)
            viewed = sum(r["in_view"] for r in selected)
            correct = sum(r["correct_in_view"] for r in selected)
            lost = sum(r["lost_in_view"] for r in selected)
            shares.append(
                (viewed / max(given, 1), correct / max(viewed, 1), lost / max(viewed, 1))
            )
            cells.append(" / ".join(f"{x:.2f}" for x in shares[-1]))
        v, c, lost = (statistics.mean(x[k] for x in shares) for k in range(3))
        print(f"| {d} | " + " | ".join(cells) + f" | {v:.2f} / {c:.3f} / {lost:.3f} |")


if __name__ == "__main__":
    main()
