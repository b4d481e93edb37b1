#!/usr/bin/env python3
"""Peers for the optcorner quality benchmark, and the plots.

    pip install opencv-python-headless scikit-image matplotlib

    python3 bench/peers.py run DIR          # DIR/detections/<peer>.json
    python3 bench/peers.py plot RESULTS.json OUTDIR [--images DIR]

`run` detects corners with OpenCV's Harris, Shi-Tomasi and FAST and with
scikit-image's Kitchen-Rosenfeld on every image of DIR/ground_truth.json and
writes, per peer, the same detection file `cargo run --release --example
bench -- evaluate` writes for optcorner: for each image a long ranked list
(low thresholds, for the precision-recall curve) and the list at the peer's
usual parameters. Scoring is done by the Rust example (`bench -- score`), one
implementation for every detector. `plot` draws precision-recall curves per
noise level from the results JSON and an overlay of detections on one image.
"""

import argparse
import json
import os
import sys
import time

import numpy as np

RANKED_CAP = 500  # longest ranked list kept per image


def load_gray(path):
    import cv2

    img = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
    if img is None:
        raise SystemExit(f"cannot read {path}")
    return img


def nms3_peaks(resp, keep):
    """3x3 non-maximum suppression: (row, col) of local maxima where keep."""
    import cv2

    dil = cv2.dilate(resp, np.ones((3, 3), np.uint8))
    rows, cols = np.nonzero((resp >= dil) & keep)
    return rows, cols


def ranked_points(xs, ys, scores, cap=RANKED_CAP):
    order = np.argsort(-np.asarray(scores, dtype=np.float64), kind="stable")[:cap]
    return [[float(xs[i]), float(ys[i]), float(scores[i])] for i in order]


def harris(img):
    import cv2

    r = cv2.cornerHarris(img.astype(np.float32), blockSize=2, ksize=3, k=0.04)
    rows, cols = nms3_peaks(r, r > 0)
    ranked = ranked_points(cols, rows, r[rows, cols])
    rows, cols = nms3_peaks(r, r > 0.01 * r.max())
    default = ranked_points(cols, rows, r[rows, cols], cap=None)
    return ranked, default


def shi_tomasi(img):
    import cv2

    def run(max_corners, quality, min_distance):
        pts, q = cv2.goodFeaturesToTrackWithQuality(
            img, maxCorners=max_corners, qualityLevel=quality,
            minDistance=min_distance, mask=None, blockSize=3)
        if pts is None:
            return []
        pts = pts.reshape(-1, 2)
        q = np.asarray(q).reshape(-1)
        return ranked_points(pts[:, 0], pts[:, 1], q, cap=None)

    return run(RANKED_CAP, 1e-4, 3), run(0, 0.01, 10)


def shi_tomasi_subpix(img):
    """Shi-Tomasi as people use it for accuracy: then cornerSubPix."""
    import cv2

    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 40, 0.01)

    def refine(points):
        if not points:
            return points
        xy = np.array([[p[0], p[1]] for p in points], dtype=np.float32).reshape(-1, 1, 2)
        cv2.cornerSubPix(img, xy, (5, 5), (-1, -1), criteria)
        xy = xy.reshape(-1, 2)
        return [[float(x), float(y)] + list(p[2:]) for (x, y), p in zip(xy, points)]

    ranked, default = shi_tomasi(img)
    return refine(ranked), refine(default)


def fast(img):
    import cv2

    def run(threshold):
        det = cv2.FastFeatureDetector_create(threshold=threshold, nonmaxSuppression=True)
        kps = det.detect(img, None)
        if not kps:
            return []
        return ranked_points([k.pt[0] for k in kps], [k.pt[1] for k in kps],
                             [k.response for k in kps], cap=None)

    ranked = run(1)[:RANKED_CAP]
    return ranked, run(10)


def kitchen_rosenfeld(img, smooth_sigma=None):
    from skimage.feature import corner_kitchen_rosenfeld, peak_local_max
    from skimage.filters import gaussian

    f = img.astype(np.float64)
    if smooth_sigma:
        f = gaussian(f, sigma=smooth_sigma, mode="nearest", preserve_range=True)
    # The measure's sign follows the polarity (bright vs dark convex corner):
    # rank by its magnitude.
    r = np.abs(corner_kitchen_rosenfeld(f, mode="nearest"))

    def run(**kw):
        pk = peak_local_max(r, min_distance=3, exclude_border=False, **kw)
        if len(pk) == 0:
            return []
        return ranked_points(pk[:, 1], pk[:, 0], r[pk[:, 0], pk[:, 1]], cap=None)

    ranked = run(threshold_abs=1e-9, num_peaks=RANKED_CAP)
    return ranked, run(threshold_rel=0.1)


def peers():
    import cv2
    import skimage

    cv = f"OpenCV {cv2.__version__}"
    sk = f"scikit-image {skimage.__version__}"
    return [
        ("opencv-harris", "OpenCV Harris", harris, cv,
         "cornerHarris(blockSize=2, ksize=3, k=0.04) + 3x3 NMS; ranked: R>0; default: R>0.01·max R"),
        ("opencv-shi-tomasi", "OpenCV Shi-Tomasi", shi_tomasi, cv,
         "goodFeaturesToTrackWithQuality(blockSize=3); ranked: qualityLevel=1e-4, minDistance=3, "
         f"maxCorners={RANKED_CAP}; default: qualityLevel=0.01, minDistance=10, maxCorners=0"),
        ("opencv-shi-tomasi-subpix", "OpenCV Shi-Tomasi + cornerSubPix", shi_tomasi_subpix, cv,
         "as opencv-shi-tomasi, then cornerSubPix(winSize=(5,5), 40 iterations, eps 0.01)"),
        ("opencv-fast", "OpenCV FAST", fast, cv,
         "FastFeatureDetector(TYPE_9_16, nonmaxSuppression); ranked: threshold=1 by response; "
         "default: threshold=10"),
        ("skimage-kr", "skimage Kitchen-Rosenfeld", kitchen_rosenfeld, sk,
         "|corner_kitchen_rosenfeld(mode='nearest')| + peak_local_max(min_distance=3); "
         "ranked: all peaks; default: threshold_rel=0.1"),
        ("skimage-kr-s1", "skimage Kitchen-Rosenfeld (σ=1 blur)",
         lambda im: kitchen_rosenfeld(im, 1.0), sk,
         "Gaussian σ=1 first, then as skimage-kr"),
    ]


def run(args):
    with open(os.path.join(args.dir, "ground_truth.json")) as fh:
        gt = json.load(fh)
    out = os.path.join(args.dir, "detections")
    os.makedirs(out, exist_ok=True)
    images = [(im["file"], load_gray(os.path.join(args.dir, im["file"]))) for im in gt["images"]]
    for name, label, fn, lib, params in peers():
        started = time.perf_counter()
        dets = []
        for file, img in images:
            ranked, default = fn(img)
            dets.append({"file": file, "ranked": ranked, "default": default})
        seconds = time.perf_counter() - started
        path = os.path.join(out, f"{name}.json")
        with open(path, "w") as fh:
            json.dump({"name": name, "label": label, "params": params,
                       "adapter": f"CPU, {lib}", "seconds": seconds, "images": dets}, fh)
        print(f"{label}: {len(images)} images in {seconds:.1f} s -> {path}", file=sys.stderr)


def save_small(fig, path, dpi):
    """Saves a figure as a palette PNG (a few tens of KB)."""
    fig.savefig(path, dpi=dpi)
    try:
        from PIL import Image

        Image.open(path).convert("RGB").quantize(colors=64).save(path, optimize=True)
    except ImportError:
        pass


def plot(args):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with open(args.results) as fh:
        res = json.load(fh)
    os.makedirs(args.outdir, exist_ok=True)
    sigmas = sorted({g["sigma"] for d in res["detectors"] for g in d["groups"]})
    fig, axes = plt.subplots(1, len(sigmas), figsize=(4.2 * len(sigmas), 4.2), sharey=True)
    axes = np.atleast_1d(axes)
    for ax, s in zip(axes, sigmas):
        for d in res["detectors"]:
            g = next((g for g in d["groups"] if g["sigma"] == s and g["polarity"] == "both"), None)
            if g is None or not g["scores"]["pr_curve"]:
                continue
            c = np.array(g["scores"]["pr_curve"])
            style = "-" if d["name"].startswith("optcorner") else "--"
            lw = 2.2 if d["name"].startswith("optcorner") else 1.2
            ax.plot(c[:, 0], c[:, 1], style, lw=lw,
                    label=f"{d['label']} (AP {g['scores']['ap']:.2f})")
        ax.set_title(f"noise σ = {s:g}")
        ax.set_xlabel("recall")
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1.02)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6.5, loc="lower left")
    axes[0].set_ylabel("precision")
    fig.suptitle(f"Precision-recall, tolerance {res['tolerance_px']:g} px, both polarities")
    fig.tight_layout()
    path = os.path.join(args.outdir, "pr_curves.png")
    save_small(fig, path, 80)
    print(f"wrote {path}", file=sys.stderr)

    if args.images:
        with open(os.path.join(args.images, "ground_truth.json")) as fh:
            gt = {im["file"]: im for im in json.load(fh)["images"]}
        det_dir = os.path.join(args.images, "detections")
        for file in args.overlay:
            im = gt[file]
            img = load_gray(os.path.join(args.images, file))
            names = args.overlay_detectors.split(",")
            fig, axes = plt.subplots(1, len(names), figsize=(4.2 * len(names), 4.4))
            for ax, name in zip(np.atleast_1d(axes), names):
                with open(os.path.join(det_dir, f"{name}.json")) as fh:
                    det = json.load(fh)
                d = next(i for i in det["images"] if i["file"] == file)
                ax.imshow(img, cmap="gray", vmin=0, vmax=255)
                t = np.array([[c["x"], c["y"]] for c in im["corners"]])
                ax.scatter(t[:, 0], t[:, 1], s=60, facecolors="none", edgecolors="lime",
                           linewidths=1.2, label="truth")
                p = np.array([q[:2] for q in d["default"]]).reshape(-1, 2)
                ax.scatter(p[:, 0], p[:, 1], s=14, c="red", marker="x", linewidths=1.0,
                           label="detected (default)")
                ax.set_title(f"{det['label']}: {len(p)} corners", fontsize=9)
                ax.set_axis_off()
            np.atleast_1d(axes)[0].legend(fontsize=7, loc="upper left")
            fig.suptitle(f"{file}: σ = {im['noise_sigma']:g}, {im['polarity']}", fontsize=10)
            fig.tight_layout()
            path = os.path.join(args.outdir, f"overlay_{os.path.splitext(file)[0]}.png")
            save_small(fig, path, 72)
            print(f"wrote {path}", file=sys.stderr)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="detect with every peer")
    r.add_argument("dir")
    p = sub.add_parser("plot", help="precision-recall curves and overlays")
    p.add_argument("results")
    p.add_argument("outdir")
    p.add_argument("--images", help="the benchmark DIR (for overlays)")
    p.add_argument("--overlay", nargs="*", default=["s08_000.png", "s08_001.png"])
    p.add_argument("--overlay-detectors",
                   default="optcorner-default,opencv-harris,opencv-shi-tomasi")
    args = ap.parse_args()
    {"run": run, "plot": plot}[args.cmd](args)


if __name__ == "__main__":
    main()
