#!/usr/bin/env python3
"""Corners of many images on a Dask cluster: one ``optcorner.Detector`` per
worker, one task per image, one JSON line per image.

    python dask_detect.py photos/ --out corners.jsonl                 # a LocalCluster here
    python dask_detect.py photos/ --scheduler tcp://HOST:8786 --out corners.jsonl
    python dask_detect.py paths.txt --backend reference --max-corners 100

INPUT is a folder (its image files as ``optcorner detect`` lists them,
``optcorner.list_images``: png jpg jpeg tif tiff bmp pgm ppm pnm pbm webp
in name order, and here also npy; subfolders only with ``-r``) or a text
file with one path or URI per line (a folder listed there is expanded the
same way; ``s3://``, ``https://`` and other URIs are read with fsspec,
which Dask depends on, so the matching fsspec backend must be installed on
the workers). Paths are read by the workers: on a real cluster they must
name the same files on every machine (a shared file system, or URIs).

Each worker holds one detector, built once by a ``distributed.WorkerPlugin``
in its ``setup`` and shared by the worker's threads (a ``Detector`` is
thread-safe and releases the GIL while it runs); a task decodes one image
on the worker and runs that detector on it. Dask does the scheduling,
retries and load balancing.

Each output line is the CLI's JSON line for that image (``image``,
``width``, ``height``, ``orientation``, ``corners`` with x, y, response,
type, type_name, opening_angle, bisector, ``counts`` and ``parameters`` with
the image's Canny thresholds), in input order. An image that fails (missing, not an
image, truncated, too large, ...) gets ``{"image": PATH, "error": REASON}``
instead, is reported on stderr, and the run goes on; the exit status is then
1 (0 when all succeeded, 2 for a usage error, as the CLI).

The workers decode with ``optcorner.imdecode``, the CLI's own decoder
(``pip install "dask[distributed]"``; ``.npy`` files are read with numpy),
so every format the CLI reads (PNG, JPEG, TIFF, BMP, PNM, WebP, at 8 or 16
bits or float) gives exactly the CLI's rows.
"""

from __future__ import annotations

import argparse
import io
import json
import math
import os
import sys
import tempfile
import threading
import time
from typing import Any, Dict, List, Optional, Tuple

PLUGIN_NAME = "optcorner-detector"


# --------------------------------------------------------------------------
# Inputs (on the client)


#: Besides the CLI's image files, folders give numpy's own.
ALSO = ("npy",)


def is_uri(path: str) -> bool:
    return "://" in path


def expand(item: str, recursive: bool) -> List[str]:
    """A path (a folder: its image files) or URI, as the images to read."""
    import optcorner

    if is_uri(item):
        import fsspec

        fs, root = fsspec.core.url_to_fs(item)
        if not fs.isdir(root):
            return [item]
        if recursive:
            found = fs.find(root)
        else:
            found = [e["name"] for e in fs.ls(root, detail=True) if e.get("type") == "file"]
        protocol = item.split("://", 1)[0]
        picked = (p for p in found if optcorner.is_image_name(p.rsplit("/", 1)[-1], also=ALSO))
        names = sorted(picked)
        return [p if is_uri(p) else f"{protocol}://{p}" for p in names]
    if os.path.isdir(item):
        return optcorner.list_images(item, recursive=recursive, also=ALSO)
    return [item]


def list_inputs(source: str, recursive: bool) -> List[str]:
    """INPUT as the list of images: a folder's image files, or the lines of
    a list file (blank lines skipped, folders expanded)."""
    if is_uri(source) or os.path.isdir(source):
        return expand(source, recursive)
    with open(source, encoding="utf-8") as f:
        lines = [line.rstrip("\r\n") for line in f]
    images: List[str] = []
    for line in lines:
        if line.strip():
            images.extend(expand(line, recursive))
    return images


# --------------------------------------------------------------------------
# On the workers


def _worker_plugin_base() -> type:
    try:
        from distributed import WorkerPlugin
    except ImportError:  # the module stays importable without dask
        return object
    return WorkerPlugin


class DetectorPlugin(_worker_plugin_base()):  # type: ignore[misc]
    """Builds the worker's one ``optcorner.Detector`` when the worker starts
    (or when the plugin is registered), for every task on that worker.

    A detector that cannot be built (no GPU adapter, say) is kept as the
    error: each image then fails with it, and the client is told at once.
    A detector that fails while detecting (a lost GPU device) is dropped and
    rebuilt for the worker's next image."""

    name = PLUGIN_NAME

    def __init__(self, backend: str, preset: str, knobs: Dict[str, Any]) -> None:
        self.backend = backend
        self.preset = preset
        self.knobs = knobs
        self.detector: Any = None
        self.error: Optional[str] = None
        self.builds = 0
        self.images = 0
        self._lock = threading.Lock()

    def setup(self, worker: Any = None) -> None:
        self.build()

    def teardown(self, worker: Any = None) -> None:
        self.detector = None

    def build(self) -> None:
        import optcorner

        with self._lock:
            if self.detector is not None:
                return
            self.builds += 1
            try:
                self.detector = optcorner.Detector(self.backend, preset=self.preset, **self.knobs)
                self.error = None
            except Exception as e:
                self.error = f"cannot build the {self.backend} detector: {type(e).__name__}: {e}"

    def get(self) -> Tuple[Any, Optional[str]]:
        """The detector, or None and why not."""
        if self.detector is None:
            self.build()
        detector = self.detector
        return (detector, None) if detector is not None else (None, self.error)

    def count_image(self) -> None:
        with self._lock:
            self.images += 1

    def lost(self, detector: Any) -> None:
        if self.detector is detector:
            self.detector = None

    def status(self) -> Dict[str, Any]:
        return {
            "backend": None if self.detector is None else self.detector.backend,
            "error": self.error,
            "builds": self.builds,
            "images": self.images,
        }

    # Pickled to the workers without its lock or detector.
    def __getstate__(self) -> Dict[str, Any]:
        return {"backend": self.backend, "preset": self.preset, "knobs": self.knobs}

    def __setstate__(self, state: Dict[str, Any]) -> None:
        self.__init__(state["backend"], state["preset"], state["knobs"])


class ImageError(Exception):
    """An image that cannot be read or decoded; the message is the reason."""


def read_bytes(path: str) -> bytes:
    try:
        if is_uri(path):
            import fsspec

            with fsspec.open(path, "rb") as f:
                data = f.read()
        else:
            with open(path, "rb") as f:
                data = f.read()
    except IsADirectoryError:
        raise ImageError("cannot read: is a directory") from None
    except OSError as e:
        raise ImageError(f"cannot read: {e.strerror or e}") from None
    except Exception as e:  # fsspec backends raise their own kinds
        raise ImageError(f"cannot read: {type(e).__name__}: {e}") from None
    if not data:
        raise ImageError("cannot decode: the file is empty")
    return data


def decode(path: str, data: bytes, max_pixels: int) -> Tuple[Any, int]:
    """The pixels as the CLI decodes them (`optcorner.imdecode`, the CLI's
    own decoder: grey at the file's depth, in the displayed orientation),
    and the EXIF orientation applied (1: none)."""
    import numpy as np

    if path.lower().endswith(".npy"):
        try:
            array = np.load(io.BytesIO(data), allow_pickle=False)
        except Exception as e:
            raise ImageError(f"cannot decode: not a readable .npy file ({e})") from None
        if array.ndim >= 2 and math.prod(array.shape[:2]) > max_pixels:
            h, w = array.shape[:2]
            raise ImageError(f"too large: {w}×{h} exceeds --max-pixels {max_pixels}")
        return array, 1

    import optcorner

    try:
        return optcorner.imdecode(data, max_pixels=max_pixels, return_orientation=True)
    except ValueError as e:  # the reason, in the CLI's words
        raise ImageError(str(e)) from None


def detect_one(path: str, shown: str, max_pixels: int) -> Dict[str, Any]:
    """One image's row (or its error row): the CLI's record, from the
    package (`Detector.detect_record`). Runs on a worker."""
    from distributed import get_worker

    plugin = get_worker().plugins[PLUGIN_NAME]
    try:
        pixels, orientation = decode(path, read_bytes(path), max_pixels)
        detector, why_not = plugin.get()
        if detector is None:
            raise ImageError(str(why_not))
        try:
            row = detector.detect_record(pixels, shown, orientation=orientation)
        except (TypeError, ValueError) as e:  # the image itself (a 4-D .npy, say)
            raise ImageError(f"cannot detect: {e}") from None
        except Exception as e:  # the detector failed (a lost GPU): rebuild it next time
            plugin.lost(detector)
            raise ImageError(f"detect failed: {type(e).__name__}: {e}") from None
    except ImageError as e:
        return {"image": shown, "error": str(e)}
    plugin.count_image()
    return row


def worker_status(dask_worker: Any) -> Dict[str, Any]:
    """The worker's detector: backend, build error, builds and images done."""
    plugin = dask_worker.plugins.get(PLUGIN_NAME)
    return {"error": "no optcorner plugin"} if plugin is None else plugin.status()


# --------------------------------------------------------------------------
# The client


class Output:
    """Standard output, or a file written under a temporary name next to it
    and renamed into place when the run ends (as the CLI's outputs)."""

    def __init__(self, target: str) -> None:
        self.target = target
        if target == "-":
            self.file = sys.stdout
            self.tmp = None
        else:
            folder = os.path.dirname(os.path.abspath(target))
            os.makedirs(folder, exist_ok=True)
            fd, self.tmp = tempfile.mkstemp(
                prefix=f".{os.path.basename(target)}.", suffix=".tmp", dir=folder
            )
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(self.tmp, 0o666 & ~umask)  # mkstemp's 0600 otherwise
            self.file = os.fdopen(fd, "w", encoding="utf-8")

    def write(self, row: Dict[str, Any]) -> None:
        self.file.write(json.dumps(row, ensure_ascii=False, separators=(",", ":"), allow_nan=False))
        self.file.write("\n")

    def commit(self) -> None:
        self.file.flush()
        if self.tmp is not None:
            self.file.close()
            os.replace(self.tmp, self.target)

    def discard(self) -> None:
        if self.tmp is not None:
            self.file.close()
            os.unlink(self.tmp)


def parse_args(argv: Optional[List[str]]) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        description="Detect corners over a folder of images (or a list of paths/URIs) on a "
        "Dask cluster, one optcorner.Detector per worker; one JSON line per image, "
        "as `optcorner detect --format jsonl` writes.",
        epilog="Every knob of `optcorner knobs` is a flag, as in `optcorner detect`.",
        allow_abbrev=False,
    )
    p.add_argument("input", help="a folder of images, or a text file of paths/URIs, one a line")
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="a running scheduler (tcp://HOST:8786); default: a LocalCluster in this process",
    )
    p.add_argument("--workers", type=int, default=1, help="LocalCluster only: worker processes [1]")
    p.add_argument(
        "--threads",
        type=int,
        default=None,
        help="LocalCluster only: threads per worker, decoding while the detector runs [all cores]",
    )
    p.add_argument("--out", default="-", metavar="FILE.jsonl", help="output file; - is stdout [-]")
    p.add_argument("-r", "--recursive", action="store_true", help="descend into subfolders")
    p.add_argument("--backend", choices=("gpu", "reference"), default="gpu")
    p.add_argument("--preset", choices=("default", "paper"), default="default")
    import optcorner

    p.add_argument(
        "--config",
        metavar="FILE.json",
        help="knobs from a JSON object keyed by knob name, as an output's \"parameters\"; "
        "the flags override it",
    )
    # The library's knob table gives the flags, as it gives the CLI's.
    for name, doc, valid, unit, default, paper, aliases in optcorner._optcorner.KNOB_TABLE:
        flags = ["--" + name.replace("_", "-")] + ["--" + a for a in aliases]
        unit = f" ({unit})" if unit else ""
        p.add_argument(
            *flags, dest=name, metavar="VALUE", help=f"{doc} Takes {valid}{unit}. [{default}]"
        )
    p.add_argument(
        "--max-pixels",
        type=int,
        default=optcorner.DEFAULT_MAX_PIXELS,
        metavar="N",
        help=f"refuse images with more pixels, from the header [{optcorner.DEFAULT_MAX_PIXELS}]",
    )
    p.add_argument("-q", "--quiet", action="store_true", help="print only errors on stderr")
    args = p.parse_args(argv)

    knobs: Dict[str, Any] = {}
    if args.config is not None:
        try:
            with open(args.config, encoding="utf-8") as f:
                knobs = json.load(f)
        except (OSError, ValueError) as e:
            p.error(f"--config {args.config}: {e}")
        if not isinstance(knobs, dict):
            p.error(f"--config {args.config}: not a JSON object of knobs")
        # What an output reports beside the knobs is not one.
        knobs.pop("canny_thresholds_used", None)
    for name in optcorner.KNOBS:
        text = getattr(args, name)
        if text is not None:
            try:
                knobs[name] = optcorner.parse_knob(name, text)
            except ValueError as e:
                p.error(f"--{name.replace('_', '-')}: {e}")
    args.knobs = knobs
    if args.max_pixels < 1 or args.workers < 1 or (args.threads is not None and args.threads < 1):
        p.error("--max-pixels, --workers and --threads must be at least 1")
    return args


def main(argv: Optional[List[str]] = None) -> int:
    args = parse_args(argv)
    try:
        import distributed
    except ImportError:
        print(
            'dask_detect: needs dask[distributed]: pip install "dask[distributed]"',
            file=sys.stderr,
        )
        return 2
    import optcorner

    if __name__ != "__main__":
        # Imported (not run as a script): the workers get this module's
        # functions and plugin by value, as they would from a script, since
        # they may not be able to import it.
        import cloudpickle

        cloudpickle.register_pickle_by_value(sys.modules[__name__])
    # The knobs are checked here first, so a bad value is a usage error and
    # not one error row per image.
    try:
        optcorner.Detector("reference", preset=args.preset, **args.knobs)
    except (TypeError, ValueError) as e:
        print(f"dask_detect: {e}", file=sys.stderr)
        return 2
    try:
        shown = list_inputs(args.input, args.recursive)
    except OSError as e:
        print(f"dask_detect: cannot read {args.input}: {e}", file=sys.stderr)
        return 2
    if not shown:
        print(f"dask_detect: no image files found in {args.input}", file=sys.stderr)
        return 2
    # Workers do not share the client's working directory.
    paths = [p if is_uri(p) else os.path.abspath(p) for p in shown]

    cluster = None
    start = time.perf_counter()
    if args.scheduler is None:
        cluster = distributed.LocalCluster(
            n_workers=args.workers,
            threads_per_worker=args.threads or os.cpu_count() or 1,
            dashboard_address=None,
        )
    client = distributed.Client(args.scheduler or cluster)
    out: Optional[Output] = None
    try:
        plugin = DetectorPlugin(args.backend, args.preset, args.knobs)
        if hasattr(client, "register_plugin"):
            client.register_plugin(plugin)
        else:  # distributed < 2023.9
            client.register_worker_plugin(plugin, name=PLUGIN_NAME)
        statuses = client.run(worker_status)
        if not statuses:
            print("dask_detect: the cluster has no workers", file=sys.stderr)
            return 1
        errors = {w: s["error"] for w, s in statuses.items() if s["error"]}
        for worker, error in errors.items():
            print(f"dask_detect: worker {worker}: {error}", file=sys.stderr)
        if len(errors) == len(statuses):
            print("dask_detect: no worker has a detector; nothing detected", file=sys.stderr)
            return 1

        out = Output(args.out)
        futures = client.map(
            detect_one, paths, shown, max_pixels=args.max_pixels, pure=False
        )
        index = {f.key: i for i, f in enumerate(futures)}
        done: Dict[int, Dict[str, Any]] = {}
        next_row = failed = corners = 0
        for future in distributed.as_completed(futures):
            i = index[future.key]
            try:
                row = future.result()
            except Exception as e:  # the task itself died (a worker lost, say)
                row = {"image": shown[i], "error": f"task failed: {type(e).__name__}: {e}"}
            future.release()
            if "error" in row:
                failed += 1
                print(f"{row['image']}: {row['error']}", file=sys.stderr)
            else:
                corners += len(row["corners"])
            done[i] = row
            while next_row in done:  # rows in input order, as the CLI
                out.write(done.pop(next_row))
                next_row += 1
        out.commit()
        out = None
        if not args.quiet:
            wall = time.perf_counter() - start
            n = len(shown)
            print(
                f"{n} image{'s' * (n != 1)}, {corners} corners, {failed} failed in {wall:.2f} s "
                f"on {len(statuses)} worker{'s' * (len(statuses) != 1)} ({args.backend})",
                file=sys.stderr,
            )
        return 1 if failed else 0
    finally:
        if out is not None:
            out.discard()
        client.close()
        if cluster is not None:
            cluster.close()


if __name__ == "__main__":
    sys.exit(main())
