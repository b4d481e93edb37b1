#!/usr/bin/env python3
"""Repeatability of corner detectors on warped photographs.

    pip install opencv-python-headless scikit-image

    python3 bench/repeatability.py all DIR [--backend gpu|reference]   # everything below
    python3 bench/repeatability.py generate DIR    # photos, warped copies, DIR/pairs.json
    cargo run --release --example repeatability -- detect DIR          # optcorner
    python3 bench/repeatability.py detect DIR      # the OpenCV / scikit-image peers
    python3 bench/repeatability.py score DIR       # DIR/repeatability.md, DIR/repeatability.json

`generate` takes the real photographs scikit-image's wheel ships (camera,
astronaut, coffee, chelsea, brick, motorcycle_left, rocket; colour ones to grey
by luma, 0.299 R + 0.587 G + 0.114 B), writes each as a grey PNG and warps it
by a fixed set of homographies (rotations about the centre, scalings about the
centre, a mild perspective, and as controls a half-pixel shift, which only
resamples, and a 90° rotation, which only permutes pixels in square photos) with cv2.warpPerspective (INTER_LINEAR, black
outside, same output size). DIR/pairs.json lists every pair and its 3x3
homography H from original to warped pixel coordinates, pixel-centre
convention (pixel (c, r) is the point (c, r); OpenCV's own convention).

Every detector writes DIR/detections/<name>.json:

    {"name", "label", "params", "adapter", "seconds",
     "images": [{"file", "width", "height", "ranked": [[x, y, score], ...]}]}

with, per image, its strongest KEEP (500) corners, strongest first, after
dropping those within BORDER (8) px of the image border.

`score` (one implementation for every detector): for each pair, the
original's corners are mapped into the warped image by H and kept if they
land at least BORDER px inside it; the warped image's corners are mapped back
by H^-1 and kept if they land at least BORDER px inside the original (so
corners of the black fill's outline drop out). Repeatability = (kept
original corners with a kept warped corner within eps px of their mapped
position) / min(kept original corners, kept warped corners), as in Schmid,
Mohr and Bauckhage (2000), with each warped corner matched at most once
(greedy, nearest pairs first), so that it cannot exceed 1 when a scaling
crowds several corners of one image onto one of the other. Reported per warp (mean over the photos) and over
all pairs, at eps = 2 and 3 px.
"""

import argparse
import glob
import json
import math
import os
import subprocess
import sys
import time

import numpy as np

KEEP = 500  # corners kept per image, strongest first
BORDER = 8  # px: corners nearer the image border are dropped
EPS = (2.0, 3.0)  # match tolerances, px

PHOTOS = ["camera.png", "astronaut.png", "coffee.png", "chelsea.png", "brick.png",
          "motorcycle_left.png", "rocket.jpg"]

# (name, label); the matrices are built per image size in homography().
WARPS = [
    ("shift0.5", "shift ½ px"),  # control: resampling only
    ("rot15", "rotation 15°"),
    ("rot30", "rotation 30°"),
    ("rot45", "rotation 45°"),
    ("rot90", "rotation 90°"),  # exact pixel permutation where w + h is even
    ("scale0.8", "scale 0.8"),
    ("scale1.25", "scale 1.25"),
    ("persp", "perspective"),
]

PEER_ORDER = ["optcorner-default", "opencv-harris", "opencv-shi-tomasi",
              "opencv-shi-tomasi-subpix", "opencv-fast", "skimage-kr", "skimage-kr-s1"]


def skimage_data_dir():
    import skimage.data

    return os.path.dirname(skimage.data.__file__)


def about_centre(m, w, h):
    """The 3x3 linear map m applied about the image centre (pixel centres)."""
    cx, cy = (w - 1) / 2.0, (h - 1) / 2.0
    t = np.array([[1, 0, cx], [0, 1, cy], [0, 0, 1]], dtype=np.float64)
    ti = np.array([[1, 0, -cx], [0, 1, -cy], [0, 0, 1]], dtype=np.float64)
    return t @ m @ ti


def homography(name, w, h):
    import cv2

    if name.startswith("shift"):
        t = float(name[5:])
        return np.array([[1, 0, t], [0, 1, t], [0, 0, 1]], dtype=np.float64)
    if name.startswith("rot"):
        a = math.radians(float(name[3:]))
        c, s = math.cos(a), math.sin(a)
        return about_centre(np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]), w, h)
    if name.startswith("scale"):
        k = float(name[5:])
        return about_centre(np.diag([k, k, 1.0]), w, h)
    if name == "persp":
        # A tilt about a horizontal axis: the top edge shrinks to 80% of its
        # length and comes down by 4% of the height, the bottom edge stays.
        x1, y1 = w - 1.0, h - 1.0
        src = np.float32([[0, 0], [x1, 0], [x1, y1], [0, y1]])
        dst = np.float32([[0.1 * x1, 0.04 * y1], [0.9 * x1, 0.04 * y1], [x1, y1], [0, y1]])
        return cv2.getPerspectiveTransform(src, dst).astype(np.float64)
    raise ValueError(name)


def to_gray(path):
    import cv2

    img = cv2.imread(path, cv2.IMREAD_COLOR)
    if img is None:
        raise SystemExit(f"cannot read {path}")
    return cv2.cvtColor(img, cv2.COLOR_BGR2GRAY)  # luma: 0.299 R + 0.587 G + 0.114 B


def generate(args):
    import cv2

    src_dir = args.photos or skimage_data_dir()
    os.makedirs(args.dir, exist_ok=True)
    photos, pairs, images = [], [], []
    for file in PHOTOS:
        stem = os.path.splitext(file)[0]
        img = to_gray(os.path.join(src_dir, file))
        h, w = img.shape
        orig = f"{stem}.png"
        cv2.imwrite(os.path.join(args.dir, orig), img)
        images.append(orig)
        photos.append({"photo": stem, "source": file, "file": orig, "width": w, "height": h})
        for warp, _ in WARPS:
            H = homography(warp, w, h)
            out = cv2.warpPerspective(img, H, (w, h), flags=cv2.INTER_LINEAR,
                                      borderMode=cv2.BORDER_CONSTANT, borderValue=0)
            name = f"{stem}_{warp}.png"
            cv2.imwrite(os.path.join(args.dir, name), out)
            images.append(name)
            pairs.append({"photo": stem, "warp": warp, "original": orig, "warped": name,
                          "width": w, "height": h, "H": H.tolist()})
    with open(os.path.join(args.dir, "pairs.json"), "w") as fh:
        json.dump({"source_dir": src_dir, "keep": KEEP, "border_px": BORDER,
                   "convention": "H maps original (x=column, y=row, pixel centres) to warped",
                   "warps": [{"warp": n, "label": l} for n, l in WARPS],
                   "photos": photos, "pairs": pairs, "images": images}, fh, indent=1)
    print(f"wrote {len(images)} images ({len(photos)} photos x {len(WARPS)} warps + "
          f"originals) and pairs.json to {args.dir}", file=sys.stderr)


# ---------------------------------------------------------------- peers


def inside(xs, ys, w, h, m=BORDER):
    xs, ys = np.asarray(xs, np.float64), np.asarray(ys, np.float64)
    return (xs >= m) & (ys >= m) & (xs <= w - 1 - m) & (ys <= h - 1 - m)


def ranked_points(xs, ys, scores, w, h, keep=KEEP):
    """Strongest `keep` of the points at least BORDER px inside the image."""
    xs, ys = np.asarray(xs, np.float64), np.asarray(ys, np.float64)
    scores = np.asarray(scores, np.float64)
    ok = np.nonzero(inside(xs, ys, w, h))[0]
    order = ok[np.argsort(-scores[ok], kind="stable")][:keep]
    return [[float(xs[i]), float(ys[i]), float(scores[i])] for i in order]


def border_mask(img):
    m = np.zeros(img.shape, np.uint8)
    m[BORDER:img.shape[0] - BORDER, BORDER:img.shape[1] - BORDER] = 255
    return m


def harris(img):
    import cv2

    h, w = img.shape
    r = cv2.cornerHarris(img.astype(np.float32), blockSize=2, ksize=3, k=0.04)
    dil = cv2.dilate(r, np.ones((3, 3), np.uint8))
    rows, cols = np.nonzero((r >= dil) & (r > 0))
    return ranked_points(cols, rows, r[rows, cols], w, h)


def shi_tomasi(img):
    import cv2

    h, w = img.shape
    pts, q = cv2.goodFeaturesToTrackWithQuality(
        img, maxCorners=KEEP, qualityLevel=1e-4, minDistance=3,
        mask=border_mask(img), blockSize=3)
    if pts is None:
        return []
    pts = pts.reshape(-1, 2)
    return ranked_points(pts[:, 0], pts[:, 1], np.asarray(q).reshape(-1), w, h)


def shi_tomasi_subpix(img):
    import cv2

    h, w = img.shape
    pts = shi_tomasi(img)
    if not pts:
        return pts
    xy = np.array([p[:2] for p in pts], dtype=np.float32).reshape(-1, 1, 2)
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 40, 0.01)
    cv2.cornerSubPix(img, xy, (5, 5), (-1, -1), criteria)
    xy = xy.reshape(-1, 2)
    return ranked_points(xy[:, 0], xy[:, 1], [p[2] for p in pts], w, h)


def fast(img):
    import cv2

    h, w = img.shape
    kps = cv2.FastFeatureDetector_create(threshold=1, nonmaxSuppression=True).detect(img, None)
    if not kps:
        return []
    return ranked_points([k.pt[0] for k in kps], [k.pt[1] for k in kps],
                         [k.response for k in kps], w, h)


def kitchen_rosenfeld(img, smooth_sigma=None):
    from skimage.feature import corner_kitchen_rosenfeld, peak_local_max
    from skimage.filters import gaussian

    h, w = img.shape
    f = img.astype(np.float64)
    if smooth_sigma:
        f = gaussian(f, sigma=smooth_sigma, mode="nearest", preserve_range=True)
    r = np.abs(corner_kitchen_rosenfeld(f, mode="nearest"))
    pk = peak_local_max(r, min_distance=3, exclude_border=BORDER, threshold_abs=1e-9,
                        num_peaks=KEEP)
    if len(pk) == 0:
        return []
    return ranked_points(pk[:, 1], pk[:, 0], r[pk[:, 0], pk[:, 1]], w, h)


def peers():
    import cv2
    import skimage

    cv = f"OpenCV {cv2.__version__}"
    sk = f"scikit-image {skimage.__version__}"
    return [
        ("opencv-harris", "OpenCV Harris", harris, cv,
         "cornerHarris(blockSize=2, ksize=3, k=0.04) + 3x3 NMS, R>0"),
        ("opencv-shi-tomasi", "OpenCV Shi-Tomasi", shi_tomasi, cv,
         f"goodFeaturesToTrackWithQuality(maxCorners={KEEP}, qualityLevel=1e-4, minDistance=3, "
         f"blockSize=3, mask: {BORDER} px border off)"),
        ("opencv-shi-tomasi-subpix", "OpenCV Shi-Tomasi + cornerSubPix", shi_tomasi_subpix, cv,
         "as opencv-shi-tomasi, then cornerSubPix(winSize=(5,5), 40 iterations, eps 0.01)"),
        ("opencv-fast", "OpenCV FAST", fast, cv,
         "FastFeatureDetector(TYPE_9_16, threshold=1, nonmaxSuppression), by response"),
        ("skimage-kr", "skimage Kitchen-Rosenfeld", kitchen_rosenfeld, sk,
         "|corner_kitchen_rosenfeld(mode='nearest')| + peak_local_max(min_distance=3)"),
        ("skimage-kr-s1", "skimage Kitchen-Rosenfeld (σ=1 blur)",
         lambda im: kitchen_rosenfeld(im, 1.0), sk, "Gaussian σ=1 first, then as skimage-kr"),
    ]


def load_pairs(d):
    path = os.path.join(d, "pairs.json")
    if not os.path.exists(path):
        raise SystemExit(f"{path} missing: run `bench/repeatability.py generate {d}` first")
    with open(path) as fh:
        return json.load(fh)


def detect(args):
    import cv2

    meta = load_pairs(args.dir)
    out = os.path.join(args.dir, "detections")
    os.makedirs(out, exist_ok=True)
    images = [(f, cv2.imread(os.path.join(args.dir, f), cv2.IMREAD_GRAYSCALE))
              for f in meta["images"]]
    for name, label, fn, lib, params in peers():
        started = time.perf_counter()
        dets = []
        for file, img in images:
            dets.append({"file": file, "width": img.shape[1], "height": img.shape[0],
                         "ranked": fn(img)})
        seconds = time.perf_counter() - started
        path = os.path.join(out, f"{name}.json")
        with open(path, "w") as fh:
            json.dump({"name": name, "label": label,
                       "params": f"{params}; border {BORDER} px dropped, strongest {KEEP} kept",
                       "adapter": f"CPU, {lib}", "seconds": seconds, "images": dets}, fh)
        mean = np.mean([len(d["ranked"]) for d in dets])
        print(f"{label}: {len(dets)} images in {seconds:.1f} s, {mean:.0f} corners per image "
              f"-> {path}", file=sys.stderr)


# ---------------------------------------------------------------- scoring


def apply_h(H, pts):
    if len(pts) == 0:
        return np.zeros((0, 2))
    p = np.hstack([pts, np.ones((len(pts), 1))]) @ np.asarray(H).T
    return p[:, :2] / p[:, 2:3]


def common_region(H, w, h, a, b):
    """Indices of a's and b's corners that land in the region both images see."""
    H = np.asarray(H, np.float64)
    a2 = apply_h(H, a)
    ka = inside(a2[:, 0], a2[:, 1], w, h) & inside(a[:, 0], a[:, 1], w, h)
    b1 = apply_h(np.linalg.inv(H), b)
    kb = inside(b1[:, 0], b1[:, 1], w, h) & inside(b[:, 0], b[:, 1], w, h)
    return np.nonzero(ka)[0], np.nonzero(kb)[0]


def repeatability(H, w, h, a, b, eps_list):
    """a, b: (N, 2) corners of the original and the warped image."""
    H = np.asarray(H, np.float64)
    ia, ib = common_region(H, w, h, a, b)
    pa, pb = apply_h(H, a)[ia], b[ib]
    n1, n2 = len(pa), len(pb)
    out = {"n_original": n1, "n_warped": n2}
    if n1 == 0 or n2 == 0:
        for e in eps_list:
            out[f"rep@{e:g}"] = float("nan")
        return out
    d = np.sqrt(((pa[:, None, :] - pb[None, :, :]) ** 2).sum(-1))
    for e in eps_list:
        m = one_to_one(d, e)
        out[f"rep@{e:g}"] = len(m) / min(n1, n2)
        if e == max(eps_list):
            out["median_error_px"] = float(np.median(m)) if len(m) else float("nan")
    return out


def one_to_one(d, eps):
    """Distances of a greedy one-to-one matching, nearest pairs first, within eps."""
    return np.asarray([d[a, b] for a, b in one_to_one_pairs(d, eps)])


def one_to_one_pairs(d, eps):
    """The (row, column) pairs of that matching, nearest first."""
    i, j = np.nonzero(d <= eps)
    order = np.argsort(d[i, j], kind="stable")
    used_a, used_b, out = set(), set(), []
    for k in order:
        a, b = int(i[k]), int(j[k])
        if a not in used_a and b not in used_b:
            used_a.add(a)
            used_b.add(b)
            out.append((a, b))
    return out


# optcorner's corner types (1..=12) as sets of quadrants, counter-clockwise
# from +x/+y with y up (I = 0 ... IV = 3): types 1-4 one quadrant, 5-8 two
# (I+II, II+III, III+IV, IV+I), 9-12 three (all but IV, I, II, III).
TYPE_QUADRANTS = {1: {0}, 2: {1}, 3: {2}, 4: {3}, 5: {0, 1}, 6: {1, 2}, 7: {2, 3}, 8: {3, 0},
                  9: {0, 1, 2}, 10: {1, 2, 3}, 11: {2, 3, 0}, 12: {3, 0, 1}}
QUADRANT_TYPE = {frozenset(q): t for t, q in TYPE_QUADRANTS.items()}


def rotation_degrees(H, x, y):
    """The local rotation of H at (x, y), degrees, as seen with y up
    (counter-clockwise positive): from the Jacobian's first column."""
    H = np.asarray(H, np.float64)
    p = np.array([x, y, 1.0])
    w = H[2] @ p
    u = (H[0] @ p) / w
    jx = (H[0, 0] - u * H[2, 0]) / w
    jy = (H[1, 0] - ((H[1] @ p) / w) * H[2, 0]) / w
    # Image rows grow downward: negate y for the angle with y up.
    return math.degrees(math.atan2(-jy, jx))


def turned_type(t, degrees):
    """Type t after a rotation of the image by `degrees` (counter-clockwise,
    y up), rounded to the nearest multiple of 90°: the quadrants move on by
    the number of quarter turns."""
    k = int(round(degrees / 90.0)) % 4
    return QUADRANT_TYPE[frozenset((q + k) % 4 for q in TYPE_QUADRANTS[t])]


def attribute_agreement(H, w, h, a, b, ia, ib, eps):
    """Type and angle agreement of the matched pairs within eps: a, b the
    detections (lists of image dicts' fields: xy, types, angles) of the
    original and the warped image, ia/ib the indices kept in the common
    region."""
    (xa, ta, aa), (xb, tb, ab) = a, b
    if len(ia) == 0 or len(ib) == 0:
        return None
    pa = apply_h(H, xa[ia])
    d = np.sqrt(((pa[:, None, :] - xb[ib][None, :, :]) ** 2).sum(-1))
    same_type, opening, bisector = [], [], []
    for i, j in one_to_one_pairs(d, eps):
        oi, wj = ia[i], ib[j]
        turn = rotation_degrees(H, xa[oi, 0], xa[oi, 1])
        same_type.append(turned_type(ta[oi], turn) == tb[wj])
        if aa[oi] is not None and ab[wj] is not None:
            opening.append(abs(aa[oi][0] - ab[wj][0]))
            diff = (ab[wj][1] - (aa[oi][1] + turn) + 180.0) % 360.0 - 180.0
            bisector.append(abs(diff))
    return {"matched": len(same_type), "same_type": int(np.sum(same_type)),
            "with_angles": len(opening), "opening_diffs": opening, "bisector_diffs": bisector}


def score(args):
    meta = load_pairs(args.dir)
    files = args.files or sorted(glob.glob(os.path.join(args.dir, "detections", "*.json")))
    dets = []
    for f in files:
        with open(f) as fh:
            dets.append(json.load(fh))
    rank = {n: i for i, n in enumerate(PEER_ORDER)}
    dets.sort(key=lambda d: (rank.get(d["name"], len(rank)), d["name"]))
    warps = [w["warp"] for w in meta["warps"]]
    labels = {w["warp"]: w["label"] for w in meta["warps"]}
    results = []
    for det in dets:
        by_file = {im["file"]: np.asarray([p[:2] for p in im["ranked"][:KEEP]],
                                          np.float64).reshape(-1, 2)
                   for im in det["images"]}
        # optcorner's detection files also carry each corner's type and angle.
        attributes = {im["file"]: (by_file[im["file"]], im["corner_types"][:KEEP],
                                   im["angles"][:KEEP])
                      for im in det["images"] if "corner_types" in im}
        per_pair = []
        for p in meta["pairs"]:
            if p["original"] not in by_file or p["warped"] not in by_file:
                raise SystemExit(f"{det['name']}: no detections for {p['original']} / {p['warped']}")
            r = repeatability(p["H"], p["width"], p["height"], by_file[p["original"]],
                              by_file[p["warped"]], EPS)
            r.update(photo=p["photo"], warp=p["warp"])
            if p["original"] in attributes and p["warped"] in attributes:
                a, b = attributes[p["original"]], attributes[p["warped"]]
                ia, ib = common_region(p["H"], p["width"], p["height"], a[0], b[0])
                r["attributes"] = attribute_agreement(p["H"], p["width"], p["height"], a, b,
                                                      ia, ib, EPS[0])
            per_pair.append(r)
        counts = [len(v) for v in by_file.values()]
        results.append({"name": det["name"], "label": det["label"], "params": det.get("params", ""),
                        "adapter": det.get("adapter", ""), "seconds": det.get("seconds", 0.0),
                        "mean_corners_per_image": float(np.mean(counts)),
                        "min_corners_per_image": int(np.min(counts)),
                        "pairs": per_pair})

    def mean(det, key, warp=None, photo=None):
        v = [r[key] for r in det["pairs"] if (warp is None or r["warp"] == warp)
             and (photo is None or r["photo"] == photo) and not math.isnan(r[key])]
        return float(np.mean(v)) if v else float("nan")

    lines = []
    n_photos = len(meta["photos"])
    lines.append(f"{n_photos} photos × {len(warps)} warps; strongest {KEEP} corners per image "
                 f"after a {BORDER} px border; common region: mapped position ≥ {BORDER} px "
                 "inside the other image. Mean over the photos per warp; \"all\": mean over "
                 "every pair.\n")
    for e in EPS:
        key = f"rep@{e:g}"
        lines.append(f"### Repeatability at {e:g} px\n")
        lines.append("| detector | " + " | ".join(labels[w] for w in warps) + " | all |")
        lines.append("|---|" + "---:|" * (len(warps) + 1))
        best = {w: max(mean(d, key, w) for d in results) for w in warps + [None]}
        for d in results:
            cells = []
            for w in warps + [None]:
                v = mean(d, key, w)
                s = f"{v:.3f}"
                cells.append(f"**{s}**" if abs(v - best[w]) < 5e-4 else s)
            lines.append(f"| {d['label']} | " + " | ".join(cells) + " |")
        lines.append("")
    lines.append(f"### Per photo (repeatability at {EPS[0]:g} px, mean over the warps)\n")
    photos = [p["photo"] for p in meta["photos"]]
    lines.append("| detector | " + " | ".join(photos) + " |")
    lines.append("|---|" + "---:|" * len(photos))
    for d in results:
        lines.append(f"| {d['label']} | " +
                     " | ".join(f"{mean(d, f'rep@{EPS[0]:g}', photo=p):.3f}" for p in photos) + " |")
    lines.append("")
    lines.append("### Corners scored\n")
    lines.append("Corners per image kept (of at most 500: a detector whose long list is shorter "
                 "is scored on what it has), and the mean of min(original, warped) in the common "
                 f"region, the denominator. Median distance of the matches within {EPS[-1]:g} px.\n")
    lines.append("| detector | corners per image (mean / min) | denominator (mean) | "
                 "median match distance px | seconds |")
    lines.append("|---|---:|---:|---:|---:|")
    for d in results:
        denom = np.mean([min(r["n_original"], r["n_warped"]) for r in d["pairs"]])
        lines.append(f"| {d['label']} | {d['mean_corners_per_image']:.0f} / "
                     f"{d['min_corners_per_image']} | {denom:.0f} | "
                     f"{mean(d, 'median_error_px'):.2f} | {d['seconds']:.1f} |")
    lines.append("")
    with_types = [d for d in results if any("attributes" in r for r in d["pairs"])]
    if with_types:
        lines.append(f"### Type and angle agreement of matched pairs ({EPS[0]:g} px)\n")
        lines.append("Detectors that report them (optcorner). **type**: share of matched pairs "
                     "whose warped corner has the original's type turned by the warp's local "
                     "rotation rounded to a multiple of 90° (types are sets of quadrants of "
                     "the axis-aligned masks, so between the axes a turned corner may fairly "
                     "change type); **opening**: median |Δ opening| in degrees over pairs where "
                     "both have an angle (the share within 10° in brackets); **bisector**: "
                     "median error of the bisector after the rotation, degrees.\n")
        lines.append("| detector | measure | " + " | ".join(labels[w] for w in warps) + " | all |")
        lines.append("|---|---|" + "---:|" * (len(warps) + 1))
        for d in with_types:
            cells = {"type": [], "opening": [], "bisector": []}
            for w in warps + [None]:
                att = [r["attributes"] for r in d["pairs"] if r.get("attributes")
                       and (w is None or r["warp"] == w)]
                m = sum(a["matched"] for a in att)
                same = sum(a["same_type"] for a in att)
                op = np.concatenate([a["opening_diffs"] for a in att] + [[]])
                bi = np.concatenate([a["bisector_diffs"] for a in att] + [[]])
                cells["type"].append(f"{same / m:.3f}" if m else "–")
                cells["opening"].append(f"{np.median(op):.1f} ({np.mean(op <= 10):.2f})"
                                        if len(op) else "–")
                cells["bisector"].append(f"{np.median(bi):.1f}" if len(bi) else "–")
            for k, v in cells.items():
                lines.append(f"| {d['label']} | {k} | " + " | ".join(v) + " |")
        lines.append("")
    lines.append("Adapters: " + "; ".join(f"{d['label']}: {d['adapter']}" for d in results))
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    with open(os.path.join(args.dir, "repeatability.md"), "w") as fh:
        fh.write(text)
    with open(os.path.join(args.dir, "repeatability.json"), "w") as fh:
        json.dump({"keep": KEEP, "border_px": BORDER, "eps_px": list(EPS), "warps": meta["warps"],
                   "photos": meta["photos"], "detectors": results}, fh)
    print(f"wrote {args.dir}/repeatability.md and repeatability.json", file=sys.stderr)


def run_all(args):
    generate(args)
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    subprocess.run(["cargo", "run", "--release", "--example", "repeatability", "--", "detect",
                    os.path.abspath(args.dir), "--backend", args.backend], cwd=root, check=True)
    detect(args)
    args.files = None
    score(args)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    g = sub.add_parser("generate", help="photos, warped copies and pairs.json")
    g.add_argument("dir")
    g.add_argument("--photos", help="folder of the photos (default: skimage.data's)")
    d = sub.add_parser("detect", help="the peers on every image")
    d.add_argument("dir")
    s = sub.add_parser("score", help="repeatability tables")
    s.add_argument("dir")
    s.add_argument("files", nargs="*", help="detection files (default: DIR/detections/*.json)")
    a = sub.add_parser("all", help="generate, optcorner, peers, score")
    a.add_argument("dir")
    a.add_argument("--photos", help="folder of the photos (default: skimage.data's)")
    a.add_argument("--backend", default="gpu", choices=["gpu", "reference"])
    args = ap.parse_args()
    {"generate": generate, "detect": detect, "score": score, "all": run_all}[args.cmd](args)


if __name__ == "__main__":
    main()
