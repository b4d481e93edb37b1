#!/usr/bin/env python3
"""What a better ranking could win on the tracking benchmark: optcorner
lists a pool of candidates (``Detector(max_corners=POOL)``, strongest
first) in frame 0 of ``track.py``'s sequences, LK tracks them all, and the
pool is re-ranked by measures taken from frame 0 alone (and, as bounds, by
oracles that know the future); each ranking's first N are scored as
``track.py`` scores a detector, against ``cv2.goodFeaturesToTrack(img, N,
0.01, 10)`` on the same sequences.

Measures, at LK's window (OpenCV, 3x3 Sobel, box windows of b px):
``min_eigen_b`` ranks by the structure tensor's smaller eigenvalue (the
Shi-Tomasi score at window b); ``ratio_b`` is its two eigenvalues' ratio
lambda_min / lambda_max (0 on a straight edge, 1 where both directions are
alike), used as a filter (drop below R, the next strongest come in) or in a
blend (log response + beta log ratio_b). ``drop within M px of the border``
is the camera path's geometry, not a measure of the corner: a bound on what
a border margin buys here. Oracles: ``drop what drifts`` drops
features that stay in view and do not track correctly (a perfect predictor
of LK's drift), ``in view first`` lists first the features that stay in
view, ``correct first`` the features that track correctly.

    python bench/track_ranking.py [--split tuning|held-out] [--pool 1500]
"""

from __future__ import annotations

import argparse
import statistics
import sys
from collections import defaultdict
from pathlib import Path
from typing import Callable, Dict, List

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import track  # noqa: E402  (the benchmark's sequences, tracking and scoring)

import optcorner  # noqa: E402

WINDOWS = (11, 15, 21)
MIN_EIGEN_WINDOWS = (3, 7, 21)


def measures(image: np.ndarray, points: np.ndarray) -> Dict[str, np.ndarray]:
    """Per point, read at its nearest pixel."""
    h, w = image.shape
    xi = np.clip(np.rint(points[:, 0]).astype(int), 0, w - 1)
    yi = np.clip(np.rint(points[:, 1]).astype(int), 0, h - 1)
    out = {}
    for b in MIN_EIGEN_WINDOWS:
        out[f"min_eigen_{b}"] = cv2.cornerMinEigenVal(image, b, 3)[yi, xi]
    for b in WINDOWS:
        e = cv2.cornerEigenValsAndVecs(image, b, 3)
        l1, l2 = e[..., 0][yi, xi], e[..., 1][yi, xi]
        out[f"ratio_{b}"] = np.minimum(l1, l2) / np.maximum(np.maximum(l1, l2), 1e-12)
    return out


Ranking = Callable[[dict], np.ndarray]


def rankings() -> Dict[str, Ranking]:
    """name -> score per pool entry (higher first; ties keep the pool's order)."""
    order = lambda s: -np.arange(len(s["correct"]), dtype=float)  # noqa: E731
    log = lambda a: np.log(np.maximum(a, 1e-12))  # noqa: E731
    table: Dict[str, Ranking] = {"optcorner's order (Detector(max_corners=N))": order}
    for b in MIN_EIGEN_WINDOWS:
        table[f"min_eigen_{b}"] = lambda s, b=b: s[f"min_eigen_{b}"]
    for b in WINDOWS:
        for r in (0.2, 0.3):
            table[f"drop ratio_{b} < {r}"] = lambda s, b=b, r=r: order(s) - 1e9 * (
                s[f"ratio_{b}"] < r
            )
        for beta in (0.5, 1.0):
            table[f"log response + {beta:g} log ratio_{b}"] = lambda s, b=b, beta=beta: log(
                s["response"]
            ) + beta * log(s[f"ratio_{b}"])
    for margin in (20, 30):
        table[f"drop within {margin} px of the border"] = lambda s, m=margin: order(s) - 1e9 * (
            s["border"] < m
        )
    table["oracle: drop what drifts"] = lambda s: order(s) - 1e9 * (s["view"] & ~s["correct"])
    table["oracle: in view first"] = lambda s: order(s) + 1e9 * s["view"]
    table["oracle: correct first"] = lambda s: order(s) + 1e9 * s["correct"]
    return table


def drift_auc(samples: List[dict], key: str, n: int) -> float:
    """Among the first n of optcorner's order that stay in view: the chance
    that a correct track has a higher ``key`` than a drifting one."""
    good = np.concatenate([s[key][:n][s["view"][:n] & s["correct"][:n]] for s in samples])
    bad = np.concatenate([s[key][:n][s["view"][:n] & ~s["correct"][:n]] for s in samples])
    if len(good) == 0 or len(bad) == 0:
        return float("nan")
    above = np.mean(good[:, None] > bad[None, :])
    return float(above + 0.5 * np.mean(good[:, None] == bad[None, :]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--split", default="held-out", choices=sorted(track.SPLITS))
    parser.add_argument("--backend", default="gpu", choices=["gpu", "reference"])
    parser.add_argument("-n", "--features", type=int, default=300)
    parser.add_argument("--pool", type=int, default=1500, help="candidates listed to re-rank")
    parser.add_argument("--frames", type=int, default=30)
    parser.add_argument("--sequences", type=int, default=3)
    args = parser.parse_args()
    n, base, names = args.features, *track.SPLITS[args.split]
    detector = optcorner.Detector(args.backend, max_corners=args.pool)

    samples = []
    for i, name in enumerate(names):
        world = track.photo(name)
        for s in range(args.sequences):
            seed = base + 10 * i + s
            images, truth = track.sequence(world, seed, args.frames + 1)
            first = images[0]
            found = detector.detect(first)
            points = np.stack([found["x"], found["y"]], 1).astype(np.float64)
            correct, _, _ = track.correct_tracks(images, truth, points)
            theirs = cv2.goodFeaturesToTrack(first, n, 0.01, 10)
            theirs = np.zeros((0, 2)) if theirs is None else theirs.reshape(-1, 2)
            theirs_correct, _, _ = track.correct_tracks(images, truth, theirs.astype(np.float64))
            samples.append(
                {
                    "photo": name,
                    "response": found["response"].astype(np.float64),
                    "correct": correct,
                    "view": track.in_view(truth, points, first.shape[1], first.shape[0]),
                    "border": np.minimum.reduce(
                        [
                            points[:, 0],
                            points[:, 1],
                            first.shape[1] - 1 - points[:, 0],
                            first.shape[0] - 1 - points[:, 1],
                        ]
                    ),
                    "theirs": int(theirs_correct.sum()),
                    **measures(first, points),
                }
            )
            print(f"{name} seed {seed}: pool {len(points)}", file=sys.stderr)

    def photo_means(values: Dict[str, List[float]]) -> Dict[str, float]:
        return {p: statistics.mean(v) for p, v in values.items()}

    theirs = defaultdict(list)
    for s in samples:
        theirs[s["photo"]].append(s["theirs"] / n)
    theirs_by_photo = photo_means(theirs)
    reference = statistics.mean(theirs_by_photo.values())
    print(
        f"\nSplit `{args.split}`, N = {n}, pool {args.pool}, optcorner {optcorner.__version__}, "
        f"OpenCV {cv2.__version__}; goodFeaturesToTrack's correct tracks, share of N: "
        f"{reference:.3f}.\n"
    )
    print(
        "| ranking of the pool, first N | correct tracks, share of N "
        "| vs goodFeaturesToTrack | photos below it |"
    )
    print("|---|---:|---:|---|")
    for label, score in rankings().items():
        ours = defaultdict(list)
        for s in samples:
            first_n = np.argsort(-score(s), kind="stable")[:n]
            ours[s["photo"]].append(s["correct"][first_n].sum() / n)
        by_photo = photo_means(ours)
        overall = statistics.mean(by_photo.values())
        below = [p for p in by_photo if by_photo[p] < theirs_by_photo[p]]
        ratio = overall / reference
        print(f"| {label} | {overall:.3f} | {ratio:.3f}x | {', '.join(below) or 'none'} |")
    print(
        "\nToday's order minus goodFeaturesToTrack, correct tracks as a share of N, per "
        "sequence: the mean and its standard error over the photo's sequences\n"
    )
    print("| photo | mean | standard error |")
    print("|---|---:|---:|")
    gaps = defaultdict(list)
    for s in samples:
        gaps[s["photo"]].append((s["correct"][:n].sum() - s["theirs"]) / n)
    everything = [g for v in gaps.values() for g in v]
    for label, values in list(gaps.items()) + [("all sequences", everything)]:
        error = statistics.stdev(values) / len(values) ** 0.5 if len(values) > 1 else float("nan")
        print(f"| {label} | {statistics.mean(values):+.3f} | {error:.3f} |")
    print(
        "\nIn view, among optcorner's first N: how well a measure tells correct tracks "
        "from drifting ones (AUC; 0.5 is chance)\n"
    )
    print("| measure | AUC |")
    print("|---|---:|")
    keys = [f"min_eigen_{b}" for b in MIN_EIGEN_WINDOWS] + [f"ratio_{b}" for b in WINDOWS]
    for key in ["response"] + keys:
        print(f"| {key} | {drift_auc(samples, key, n):.3f} |")


if __name__ == "__main__":
    main()
