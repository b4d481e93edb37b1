"""optcorner: the Optimal Corner Detector (Rangarajan, Shah & Van Brackle,
1989) on the GPU (wgpu compute shaders; software Vulkan such as lavapipe
counts) or on the f64 CPU reference. numpy in, corners out.

>>> import numpy as np, optcorner
>>> image = np.full((64, 64), 50, np.uint8); image[20:45, 20:45] = 200
>>> corners = optcorner.Detector(backend="reference").detect(image)
>>> len(corners), corners.dtype.names
(4, ('x', 'y', 'response', 'type', 'opening_angle', 'bisector'))

Images: a 2-D array (H, W) of uint8 (0-255), uint16 (0-65535) or float32
(0-1; float64 and float16 are converted to float32), or (H, W, 3) RGB /
(H, W, 4) RGBA of those, made grey as the CLI does (Rec. 709 luma
0.2126 R + 0.7152 G + 0.0722 B on the stored values, alpha ignored). Any
strides are accepted (the pixels are copied). NaN and infinite pixels count
as 0, as in the CLI.

A region of interest (``mask=``, as OpenCV's goodFeaturesToTrack takes
one): a 2-D bool or uint8 array of the image's (H, W), nonzero allowed. No
corner is reported where it is 0; the relative threshold's maximum is taken
over allowed pixels, and masked pixels do not suppress allowed ones. Edges
and Canny's thresholds still come from the whole image.

The knobs (keyword arguments of `Detector`, `Detector.paper` and `detect`)
are the library's knob table, the same names as the CLI's `detect` flags
(with underscores) and the keys of its JSON "parameters"; the table below
is made from it at import.
"""

from __future__ import annotations

import json
import math
import numbers
import os
import threading
from typing import Any, Dict, Iterable, List, Optional, Tuple

import numpy as np

from . import _optcorner
from ._optcorner import NoAdapterError

__all__ = [
    "CORNER_DTYPE",
    "CORNER_TYPES",
    "IMAGE_EXTENSIONS",
    "KNOBS",
    "OVERLAY_SUFFIX",
    "Detector",
    "NoAdapterError",
    "detect",
    "good_features_to_track",
    "imdecode",
    "imread",
    "is_image_name",
    "list_images",
    "parse_knob",
    "to_cv",
]

__version__: str = _optcorner.__version__

#: `imread`'s default pixel limit: the CLI's ``--max-pixels`` default.
DEFAULT_MAX_PIXELS: int = _optcorner.DEFAULT_MAX_PIXELS

#: The keyword knobs, in the CLI's order.
KNOBS: Tuple[str, ...] = tuple(_optcorner.KNOBS)

#: The extensions the CLI picks from folders (lower case; compare
#: case-insensitively), and the suffix of its overlays, which it skips.
IMAGE_EXTENSIONS: Tuple[str, ...] = tuple(_optcorner.IMAGE_EXTENSIONS)
OVERLAY_SUFFIX: str = _optcorner.OVERLAY_SUFFIX


def parse_knob(name: str, text: str) -> Any:
    """A knob's value written as the CLI's flag takes it (``"3"``,
    ``"auto"``, ``"false"``), as its keyword takes it (``3``, ``None``,
    ``False``); ``name`` with underscores or dashes. Raises ``ValueError``
    naming the knob for an unknown knob or a bad value."""
    return _optcorner.parse_knob(name, text)


def _max_pixels(max_pixels: Any) -> int:
    if isinstance(max_pixels, bool) or not isinstance(max_pixels, numbers.Integral):
        raise TypeError(f"max_pixels must be an int, got {type(max_pixels).__name__}")
    if not 1 <= max_pixels < 2**64:
        raise ValueError(f"max_pixels must be at least 1, got {max_pixels}")
    return int(max_pixels)


def imread(
    path: Any, *, max_pixels: int = DEFAULT_MAX_PIXELS, return_orientation: bool = False
) -> Any:
    """The image file at ``path`` decoded exactly as ``optcorner detect``
    decodes it, so that ``Detector.detect(imread(path))`` gives the CLI's
    corners for that file: PNG, JPEG, TIFF, BMP, PNM or WebP (format from
    the content, else the extension), its EXIF orientation applied, made
    grey with the CLI's Rec. 709 luma (alpha dropped) at the file's own
    depth: a 2-D array (H, W) of uint8, uint16 for 16-bit files, or
    float32 for float TIFF (values as stored, 0-1 being black to white).

    ``max_pixels``: refuse images with more pixels, from the header (the
    CLI's ``--max-pixels``). ``return_orientation=True`` returns
    ``(array, orientation)``, the EXIF orientation applied (1: none), as
    the CLI's JSON ``orientation``.

    Raises ``OSError`` (``FileNotFoundError``, ``IsADirectoryError`` ...)
    when the file cannot be read, and ``ValueError`` naming the file and the
    reason when it is not an image this reads (unsupported format, corrupt,
    truncated, too large)."""
    limit = _max_pixels(max_pixels)
    hint = ""
    if isinstance(path, (bytearray, memoryview)):
        hint = "; to read an image file's bytes use optcorner.imdecode(data)"
    name = _path("path", path, hint)
    if os.path.isdir(name):
        import errno

        raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), name)
    array, orientation = _optcorner.imread(name, limit)
    return (array, orientation) if return_orientation else array


def list_images(folder: Any, *, recursive: bool = False, also: Iterable[str] = ()) -> List[str]:
    """The image files in ``folder`` as ``optcorner detect FOLDER`` lists
    them: sorted by name, depth first, subfolders only with
    ``recursive=True`` (symlinked files followed, symlinked folders not),
    files picked by extension (`IMAGE_EXTENSIONS`, any case; ``also``: more
    extensions, such as ``("npy",)``), the CLI's overlays left out. Raises
    ``OSError`` (``FileNotFoundError``, ``NotADirectoryError``,
    ``PermissionError`` ...) naming the folder that cannot be listed."""
    found = _optcorner.list_images(_path("folder", folder), bool(recursive), _extensions(also))
    return [os.fsdecode(p) for p in found]


def is_image_name(name: str, *, also: Iterable[str] = ()) -> bool:
    """Whether `list_images` picks a file so named (its extension, any case;
    not an overlay): for listings the package does not make itself, such
    as an object store's."""
    return _optcorner.is_image_name(_path("name", name), _extensions(also))


def _path(what: str, value: Any, hint: str = "") -> str:
    """A str, bytes or os.PathLike path as a str (undecodable bytes kept as
    os.fsdecode keeps them), or a TypeError naming the argument (and
    ending with ``hint``)."""
    try:
        return os.fsdecode(value)
    except TypeError:
        kind = type(value).__name__
        raise TypeError(f"{what} must be a str or os.PathLike, got {kind}{hint}") from None


def _extensions(also: Iterable[str]) -> List[str]:
    """``also`` as lower-case extensions without the dot, or a TypeError
    naming the value."""
    if isinstance(also, (str, bytes)):
        kind = type(also).__name__
        raise TypeError(f"also must be extensions such as ('npy',), not the {kind} {also!r}")
    try:
        items = list(also)
    except TypeError:
        raise TypeError(f"also must be extensions such as ('npy',), got {type(also).__name__}") from None
    for e in items:
        if not isinstance(e, str):
            raise TypeError(f"also: each extension must be a str, got {e!r}")
    return [e.lower().lstrip(".") for e in items]


def imdecode(
    data: Any, *, max_pixels: int = DEFAULT_MAX_PIXELS, return_orientation: bool = False
) -> Any:
    """`imread` of an image file's bytes (``bytes``, ``bytearray`` or
    ``memoryview``) already in memory: the same pixels as `imread` of that
    file, the format from the content. Raises ``ValueError`` for bytes that
    are not an image this reads."""
    limit = _max_pixels(max_pixels)
    if not isinstance(data, (bytes, bytearray, memoryview)):
        raise TypeError(f"data must be bytes, got {type(data).__name__}")
    array, orientation = _optcorner.imdecode(bytes(data), limit)
    return (array, orientation) if return_orientation else array


def _knob_table() -> str:
    rows = []
    for name, doc, valid, unit, default, paper in _optcorner.KNOB_HELP:
        value = default if default == paper else f"{default}; paper preset {paper}"
        unit = f", {unit}" if unit else ""
        rows.append(f"{name}\n    {doc} ({valid}{unit}) [default {value}]")
    return "\n".join(rows)


__doc__ = (__doc__ or "") + "\n" + _knob_table() + "\n"

#: Corner type number (the ``type`` field) -> its name, as the CLI's
#: ``type_name`` (``"quadrant-I"``, ...).
CORNER_TYPES: Dict[int, str] = dict(_optcorner.CORNER_TYPES)

#: One corner: position (pixel centres, x the column, y the row, from 0 at
#: the top-left pixel), cornerness, type number, and the opening angle and
#: bisector in degrees (NaN where the window holds no two edges).
CORNER_DTYPE = np.dtype(
    [
        ("x", "=f4"),
        ("y", "=f4"),
        ("response", "=f4"),
        ("type", "=i4"),
        ("opening_angle", "=f4"),
        ("bisector", "=f4"),
    ]
)
assert CORNER_DTYPE.itemsize == _optcorner.RECORD_BYTES

_BACKENDS = ("gpu", "reference")


def _as_image(image: Any, what: str = "image") -> np.ndarray:
    """The array the Rust side reads, or a TypeError/ValueError that names
    what is wrong."""
    accepted = (
        "a numpy array (H, W), (H, W, 3) or (H, W, 4) of uint8, uint16 or float32 "
        "(float64 and float16 are converted to float32)"
    )
    if image is None or isinstance(image, (str, bytes, os.PathLike)):
        hint = "; to read an image file use optcorner.imread(path)" if image is not None else ""
        shown = "None" if image is None else f"{type(image).__name__} {image!r}"
        raise TypeError(f"{what} must be {accepted}, got {shown}{hint}")
    if isinstance(image, np.ndarray):
        array = image
    else:
        try:
            array = np.asarray(image)
        except Exception as e:  # ragged lists and the like
            raise TypeError(f"{what} must be a numpy array, got {type(image).__name__}: {e}") from None
    dtype = array.dtype
    if dtype.kind not in "uif" or dtype.fields is not None:
        kind = {
            "O": "object",
            "c": "complex",
            "b": "bool",
            "U": "str",
            "S": "bytes",
            "V": "structured/void",
            "M": "datetime",
            "m": "timedelta",
        }.get(dtype.kind, str(dtype))
        kind = "" if kind == str(dtype) else f" ({kind})"
        passed = "a numpy array" if isinstance(image, np.ndarray) else type(image).__name__
        raise TypeError(f"{what} must be {accepted}, got {passed} of dtype {dtype}{kind}")
    if array.ndim not in (2, 3) or (array.ndim == 3 and array.shape[2] not in (1, 3, 4)):
        raise ValueError(
            f"{what} must be 2-D (H, W) or 3-D (H, W, 1|3|4), got {array.ndim}-D "
            f"shape {array.shape}"
        )
    if array.size == 0:
        raise ValueError(f"{what} is empty (shape {array.shape}): it needs at least one pixel")
    if dtype.kind == "f":
        if dtype != np.float32 or not dtype.isnative:
            array = array.astype(np.float32)
    elif dtype.newbyteorder("=") in (np.dtype(np.uint8), np.dtype(np.uint16)):
        if not dtype.isnative:
            array = array.astype(dtype.newbyteorder("="))
    else:
        raise TypeError(
            f"{what} has dtype {dtype}; it must be uint8 (0-255), uint16 (0-65535) or "
            "float32 (0-1): convert it, e.g. with .astype(np.uint8)"
        )
    return array


def _as_mask(mask: Any, image: np.ndarray) -> np.ndarray:
    """The region of interest as the Rust side reads it (2-D uint8 of the
    image's height and width), or a TypeError/ValueError that names what is
    wrong."""
    array = mask if isinstance(mask, np.ndarray) else np.asarray(mask)
    if array.dtype != np.bool_ and array.dtype != np.uint8:
        raise TypeError(
            f"mask has dtype {array.dtype}; it must be bool or uint8 (nonzero allowed): "
            "convert it, e.g. with mask != 0"
        )
    shape = tuple(image.shape[:2])
    if array.shape != shape:
        raise ValueError(
            f"mask has shape {tuple(array.shape)} but the image has shape {tuple(image.shape)}: "
            f"the mask must be 2-D {shape} (the image's height and width)"
        )
    # bool is one byte of 0 or 1, so the view is the uint8 mask.
    return np.ascontiguousarray(array).view(np.uint8)


def _detect_raw(raw: Any, image: Any, mask: Any) -> Tuple[np.ndarray, Dict[str, Optional[float]]]:
    array = _as_image(image)
    if mask is None:
        return raw.detect(array)
    return raw.detect(array, _as_mask(mask, array))


class Detector:
    """A corner detector, built once (pipelines, buffers) and used for many
    images; thread-safe, and the GIL is released while it runs.

    ``backend``: ``"gpu"`` (any wgpu adapter; software Vulkan counts) or
    ``"reference"`` (the f64 CPU code, no GPU). ``preset``: ``"default"``
    (the project's tuned choice) or ``"paper"`` (the paper's literal
    method); the knobs (see the module's docstring, or ``optcorner.KNOBS``)
    override it, as the CLI's flags override ``--preset``.

    Raises ``NoAdapterError`` when ``backend="gpu"`` finds no adapter,
    ``TypeError`` for an unknown knob or one of the wrong type, and
    ``ValueError`` for a value out of range.
    """

    __slots__ = ("_raw", "_preset", "_knobs")

    def __init__(self, backend: str = "gpu", *, preset: str = "default", **knobs: Any) -> None:
        if backend not in _BACKENDS:
            raise ValueError(f'backend must be "gpu" or "reference", got {backend!r}')
        self._preset = preset
        self._knobs = dict(knobs)
        self._raw = _optcorner.RawDetector(backend, preset, knobs)

    @classmethod
    def paper(cls, backend: str = "gpu", **knobs: Any) -> "Detector":
        """The paper's literal method (raw masks, 9x9, candidates that are
        themselves edge pixels, no NMS, no border margin, no refinement,
        Canny thresholds 4 and 10), the knobs given overriding it."""
        return cls(backend, preset="paper", **knobs)

    @property
    def backend(self) -> str:
        """``"gpu"`` or ``"reference"``."""
        return self._raw.backend

    @property
    def config(self) -> Dict[str, Any]:
        """The knob values, keyed by knob name: the same object as the
        CLI's JSON ``"parameters"`` (where each image's output adds
        ``canny_thresholds_used``, the thresholds `detect_with_thresholds`
        returns), and what ``optcorner detect --config FILE.json`` reads."""
        return json.loads(self._raw.config_json())

    def detect(self, image: Any, mask: Any = None) -> np.ndarray:
        """The corners of ``image``, strongest first: a structured array of
        `CORNER_DTYPE` (fields x, y, response, type, opening_angle,
        bisector). ``mask``: a region of interest, 2-D bool or uint8 of the
        image's (H, W), nonzero allowed (see the module's docstring); a
        wrong shape raises ValueError naming both."""
        records, _ = _detect_raw(self._raw, image, mask)
        return records.view(CORNER_DTYPE)

    def detect_with_thresholds(
        self, image: Any, mask: Any = None
    ) -> Tuple[np.ndarray, Dict[str, Optional[float]]]:
        """`detect`, and the Canny thresholds the image ran with:
        ``{"low", "high", "noise_level"}`` (``noise_level`` None for
        absolute thresholds). With them as ``canny_low``/``canny_high`` the
        run repeats."""
        records, used = _detect_raw(self._raw, image, mask)
        return records.view(CORNER_DTYPE), used

    def detect_with_info(self, image: Any, mask: Any = None) -> Tuple[np.ndarray, Dict[str, Any]]:
        """`detect`, and what the CLI's JSON says of the run besides the
        corners: ``{"canny_thresholds_used": {"low", "high", "noise_level"},
        "counts": {...}}``. ``counts`` says how long the list was before
        each of its last cuts: ``passed`` (corners that passed every test of
        the detector), ``spaced`` and ``spread`` (those the spacing,
        ``nms_radius``, and the grid, ``cell_size``, kept), ``listed`` (the
        ones returned), ``max_corners``, ``threshold_relative`` (the relative
        threshold the run used) and ``limit``: ``"max_corners"`` where it
        cut the list, else ``"passed"`` (the image held no more that pass:
        lower the thresholds for more). With ``max_corners`` on texture the
        GPU backend looks only at the strongest candidates, enough for the
        list; ``passed``, ``spaced`` and ``spread`` then count among those."""
        array = _as_image(image)
        if mask is None:
            records, used, counts = self._raw.detect_counted(array)
        else:
            records, used, counts = self._raw.detect_counted(array, _as_mask(mask, array))
        return records.view(CORNER_DTYPE), {"canny_thresholds_used": used, "counts": counts}

    def detect_record(
        self, image: Any, name: str, *, orientation: int = 1, mask: Any = None
    ) -> Dict[str, Any]:
        """The record ``optcorner detect`` writes for this image, as a dict
        (its ``--format jsonl`` line, parsed): ``name`` as its ``"image"``,
        the size, ``orientation`` (the EXIF orientation applied before, 1:
        none), the corners with the CLI's fields and numbers, ``counts`` and
        ``parameters`` (the configuration and the Canny thresholds used)."""
        array = _as_image(image)
        roi = None if mask is None else _as_mask(mask, array)
        return json.loads(self._raw.detect_record(array, name, orientation, roi))

    def detect_many(self, images: Iterable[Any]) -> List[np.ndarray]:
        """`detect` for each image, with this one detector (no rebuild) and
        the GIL released for the whole batch. The first bad image raises,
        naming its index."""
        arrays = [_as_image(a, f"image {i}") for i, a in enumerate(images)]
        return [records.view(CORNER_DTYPE) for records, _ in self._raw.detect_many(arrays)]

    def __repr__(self) -> str:
        knobs = "".join(f", {k}={v!r}" for k, v in self._knobs.items())
        preset = "" if self._preset == "default" else f", preset={self._preset!r}"
        return f"optcorner.Detector({self.backend!r}{preset}{knobs})"


_cache: Dict[Tuple[Any, ...], Detector] = {}
_cache_lock = threading.Lock()
_CACHE_SIZE = 8


def detect(
    image: Any,
    backend: str = "gpu",
    *,
    preset: str = "default",
    mask: Any = None,
    **knobs: Any,
) -> np.ndarray:
    """`Detector.detect` with a detector cached per (backend, preset, knobs):
    the first call with a given set builds it, later ones reuse it. ``mask``
    is `Detector.detect`'s region of interest (an input, not part of the
    cache key)."""
    try:
        key = (backend, preset, tuple(sorted(knobs.items())))
        hash(key)
    except TypeError:
        return Detector(backend, preset=preset, **knobs).detect(image, mask)
    with _cache_lock:
        detector = _cache.get(key)
    if detector is None:
        detector = Detector(backend, preset=preset, **knobs)
        with _cache_lock:
            if len(_cache) >= _CACHE_SIZE:
                _cache.pop(next(iter(_cache)))
            detector = _cache.setdefault(key, detector)
    return detector.detect(image, mask)


def to_cv(corners: np.ndarray) -> np.ndarray:
    """The corners' positions as OpenCV's ``goodFeaturesToTrack`` returns
    them: an (N, 1, 2) float32 array of (x, y)."""
    if not isinstance(corners, np.ndarray) or corners.dtype.names is None:
        raise TypeError("to_cv takes the structured array detect returns")
    if "x" not in corners.dtype.names or "y" not in corners.dtype.names:
        raise ValueError("to_cv needs fields x and y")
    out = np.empty((corners.shape[0], 1, 2), np.float32)
    out[:, 0, 0] = corners["x"]
    out[:, 0, 1] = corners["y"]
    return out


#: OpenCV's keyword names, and what this package calls them (or why none).
_OPENCV_KEYWORDS = {
    "maxCorners": "max_corners",
    "qualityLevel": "quality_level",
    "minDistance": "min_distance",
    "blockSize": None,
    "gradientSize": None,
    "useHarrisDetector": None,
    "k": None,
    "corners": None,
}

def _gftt_knobs(max_corners: Any, quality_level: Any, min_distance: Any) -> Dict[str, Any]:
    """OpenCV's three numbers as knobs, checked as OpenCV checks them (and a
    little more), with errors that name the argument."""
    if isinstance(max_corners, (bool, np.bool_)) or not isinstance(max_corners, numbers.Integral):
        raise TypeError(f"max_corners must be an int, got {type(max_corners).__name__}")
    if max_corners < 0:
        raise ValueError(
            f"max_corners must be >= 0 (0: no limit, as in OpenCV), got {int(max_corners)}"
        )
    names = (("quality_level", quality_level), ("min_distance", min_distance))
    for name, value in names:
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
            raise TypeError(f"{name} must be a number, got {type(value).__name__}")
    quality, distance = float(quality_level), float(min_distance)
    if not 0.0 < quality <= 1.0:  # NaN fails too
        raise ValueError(
            f"quality_level must be in (0, 1], a fraction of the best score, got {quality_level!r}"
        )
    if not (0.0 <= distance and math.isfinite(distance)):
        raise ValueError(f"min_distance must be a finite number of px >= 0, got {min_distance!r}")
    return {
        "max_corners": int(max_corners) if max_corners > 0 else None,
        "threshold_relative": quality,
        # OpenCV's rule: a corner goes for a stronger one it kept within the
        # distance (the list's spacing, not the suppression's radius).
        "min_distance": distance,
    }


def good_features_to_track(
    image: Any,
    max_corners: Any,
    quality_level: Any,
    min_distance: Any,
    mask: Any = None,
    *,
    backend: str = "gpu",
    preset: str = "default",
    **knobs: Any,
) -> np.ndarray:
    """The corners' positions as ``cv2.goodFeaturesToTrack(image,
    maxCorners, qualityLevel, minDistance, mask=mask)`` returns them: an
    (K, 1, 2) float32 array of (x, y), strongest first, K <= max_corners;
    (0, 1, 2) when there are none (never None).

    The arguments are knobs: ``max_corners`` is ``max_corners`` (0: no
    limit, as in OpenCV); ``quality_level`` is ``threshold_relative`` (a
    corner needs a score of at least this fraction of the image's best
    *score*, where OpenCV takes the fraction of the best minimum
    eigenvalue); ``min_distance`` (px) is ``min_distance``, the list's
    spacing (as OpenCV's: a corner within it of a stronger corner kept is
    dropped; at exactly the distance too, where OpenCV keeps it); ``mask`` is the region of interest (2-D bool or uint8 of the
    image's (H, W), nonzero allowed). The other knobs (``cell_size`` to
    spread the corners over the frame, ...) and ``backend``/``preset`` are
    `detect`'s, with its cached detector. Raises TypeError or ValueError
    naming the argument that is wrong."""
    for name in knobs:
        if name in _OPENCV_KEYWORDS:
            ours = _OPENCV_KEYWORDS[name]
            hint = (
                f"its argument here is {ours}"
                if ours is not None
                else "it has no counterpart here (the detector's window is half_size)"
            )
            raise TypeError(f"good_features_to_track takes no OpenCV keyword {name!r}: {hint}")
    for name in ("max_corners", "threshold_relative", "min_distance"):
        if name in knobs:
            raise TypeError(
                f"good_features_to_track sets {name} from its arguments "
                "(max_corners, quality_level, min_distance); do not pass it as a knob"
            )
    knobs.update(_gftt_knobs(max_corners, quality_level, min_distance))
    return to_cv(detect(image, backend, preset=preset, mask=mask, **knobs))
