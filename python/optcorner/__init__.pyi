"""Type stubs of optcorner: numpy in, corners out (see the module docstring
for the knob table)."""

import os
from typing import Any, Dict, Iterable, List, Literal, Optional, Tuple, TypedDict, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

#: `imread`'s default pixel limit: the CLI's ``--max-pixels`` default.
DEFAULT_MAX_PIXELS: int

#: The keyword knobs, in the CLI's order.
KNOBS: Tuple[str, ...]
#: Corner type number (the ``type`` field) -> name ("quadrant-I", ...).
CORNER_TYPES: Dict[int, str]
#: The extensions the CLI picks from folders (lower case; compare
#: case-insensitively), and the suffix of its overlays, which it skips.
IMAGE_EXTENSIONS: Tuple[str, ...]
OVERLAY_SUFFIX: str
#: x, y, response (float32), type (int32), opening_angle, bisector (float32,
#: NaN where absent).
CORNER_DTYPE: np.dtype[np.void]

Backend = Literal["gpu", "reference"]
Preset = Literal["default", "paper"]
ImageLike = npt.ArrayLike
#: A region of interest: 2-D bool or uint8 of the image's (H, W), nonzero
#: allowed.
MaskLike = npt.ArrayLike

class NoAdapterError(RuntimeError):
    """No GPU adapter was found; ``apt-get install mesa-vulkan-drivers``
    gives a software one, and ``backend="reference"`` needs none."""

class Counts(TypedDict):
    """How long one image's list was before each of its last cuts, as the
    CLI's JSON ``"counts"``."""

    passed: int
    spaced: int
    spread: int
    listed: int
    max_corners: Optional[int]
    threshold_relative: float
    limit: Literal["max_corners", "passed"]

class Info(TypedDict):
    """What the CLI's JSON says of one image's run besides the corners."""

    canny_thresholds_used: "Thresholds"
    counts: Counts

class Parameters(TypedDict):
    """The knob values: the CLI's JSON ``"parameters"`` object (every key a
    knob of ``KNOBS``, in its order; a test checks the two agree)."""

    half_size: int
    z: float
    cone_reference: Literal["paper", "symmetric"]
    zero_mean: bool
    threshold_relative: Optional[float]
    threshold_absolute: float
    canny_sigma: float
    canny_thresholds: Literal["adaptive", "absolute"]
    canny_low: Optional[float]
    canny_high: Optional[float]
    canny_noise_multiple: Optional[float]
    canny_contrast_fraction: Optional[float]
    canny_low_ratio: Optional[float]
    edge_radius: int
    angle_tolerance_degrees: float
    edge_gate: bool
    angle_gate: bool
    evidence_weight: float
    evidence_sigma: float
    evidence_noise_multiple: float
    evidence_min_ratio: float
    nms_radius: int
    min_distance: Optional[float]
    border_margin: int
    refine_radius: int
    cell_size: Optional[int]
    max_per_cell: int
    max_corners: Optional[int]
    tile_size: Optional[int]

class Thresholds(TypedDict):
    low: float
    high: float
    noise_level: Optional[float]

class Detector:
    """A corner detector built once and used for many images; thread-safe,
    the GIL released while it runs."""

    def __init__(
        self,
        backend: Backend = "gpu",
        *,
        preset: Preset = "default",
        half_size: int = ...,
        z: float = ...,
        cone_reference: Literal["paper", "symmetric"] = ...,
        zero_mean: bool = ...,
        threshold_relative: Union[float, None, Literal["auto"]] = ...,
        threshold_absolute: float = ...,
        canny_sigma: float = ...,
        canny_thresholds: Literal["adaptive", "absolute"] = ...,
        canny_low: Optional[float] = ...,
        canny_high: Optional[float] = ...,
        canny_noise_multiple: Optional[float] = ...,
        canny_contrast_fraction: Optional[float] = ...,
        canny_low_ratio: Optional[float] = ...,
        edge_radius: int = ...,
        angle_tolerance_degrees: float = ...,
        edge_gate: bool = ...,
        angle_gate: bool = ...,
        evidence_weight: float = ...,
        evidence_sigma: float = ...,
        evidence_noise_multiple: float = ...,
        evidence_min_ratio: float = ...,
        nms_radius: int = ...,
        min_distance: Optional[float] = ...,
        border_margin: int = ...,
        refine_radius: int = ...,
        cell_size: Optional[int] = ...,
        max_per_cell: int = ...,
        max_corners: Union[int, None, Literal["all"]] = ...,
        tile_size: Union[int, None, Literal["auto"]] = ...,
    ) -> None: ...
    @classmethod
    def paper(cls, backend: Backend = "gpu", **knobs: Any) -> "Detector":
        """The paper's literal method, the knobs given overriding it."""
    @property
    def backend(self) -> Backend: ...
    @property
    def config(self) -> Parameters:
        """The knob values, as the CLI's JSON ``"parameters"``."""
    def detect(self, image: ImageLike, mask: Optional[MaskLike] = None) -> npt.NDArray[np.void]:
        """The corners, strongest first (a structured array of CORNER_DTYPE);
        none where ``mask`` is 0."""
    def detect_with_thresholds(
        self, image: ImageLike, mask: Optional[MaskLike] = None
    ) -> Tuple[npt.NDArray[np.void], Thresholds]:
        """`detect`, and the Canny thresholds the image ran with."""
    def detect_with_info(
        self, image: ImageLike, mask: Optional[MaskLike] = None
    ) -> Tuple[npt.NDArray[np.void], Info]:
        """`detect`, and the thresholds it ran with and the counts of its list's last cuts."""
    def detect_record(
        self, image: ImageLike, name: str, *, orientation: int = 1, mask: Optional[MaskLike] = None
    ) -> Dict[str, Any]:
        """The record ``optcorner detect`` writes for this image (its JSON line, parsed)."""
    def detect_many(self, images: Iterable[ImageLike]) -> List[npt.NDArray[np.void]]:
        """`detect` of each image, one detector, the GIL released throughout."""

def detect(
    image: ImageLike,
    backend: Backend = "gpu",
    *,
    preset: Preset = "default",
    mask: Optional[MaskLike] = None,
    **knobs: Any,
) -> npt.NDArray[np.void]:
    """`Detector.detect` with a detector cached per (backend, preset, knobs)."""

#: What `imread` returns: 2-D (H, W) uint8, uint16 (16-bit files) or
#: float32 (float TIFF).
GrayArray = Union[npt.NDArray[np.uint8], npt.NDArray[np.uint16], npt.NDArray[np.float32]]

@overload
def imread(
    path: Union[str, bytes, "os.PathLike[Any]"],
    *,
    max_pixels: int = ...,
    return_orientation: Literal[False] = ...,
) -> GrayArray: ...
@overload
def imread(
    path: Union[str, bytes, "os.PathLike[Any]"],
    *,
    max_pixels: int = ...,
    return_orientation: Literal[True],
) -> Tuple[GrayArray, int]: ...
def list_images(
    folder: Union[str, bytes, "os.PathLike[str]", "os.PathLike[bytes]"],
    *,
    recursive: bool = ...,
    also: Iterable[str] = ...,
) -> List[str]: ...
def is_image_name(
    name: Union[str, bytes, "os.PathLike[str]", "os.PathLike[bytes]"], *, also: Iterable[str] = ...
) -> bool: ...
@overload
def imdecode(
    data: Union[bytes, bytearray, memoryview],
    *,
    max_pixels: int = ...,
    return_orientation: Literal[False] = ...,
) -> GrayArray: ...
@overload
def imdecode(
    data: Union[bytes, bytearray, memoryview],
    *,
    max_pixels: int = ...,
    return_orientation: Literal[True],
) -> Tuple[GrayArray, int]: ...

def good_features_to_track(
    image: ImageLike,
    max_corners: int,
    quality_level: float,
    min_distance: float,
    mask: Optional[MaskLike] = None,
    *,
    backend: Backend = "gpu",
    preset: Preset = "default",
    **knobs: Any,
) -> npt.NDArray[np.float32]:
    """(K, 1, 2) float32 positions, strongest first, as cv2.goodFeaturesToTrack
    returns them ((0, 1, 2) for none): max_corners -> max_corners (0: all),
    quality_level -> threshold_relative, min_distance -> min_distance (the
    list's spacing, OpenCV's rule), mask -> the region of interest; the other
    knobs as `detect`'s."""

def parse_knob(name: str, text: str) -> Any:
    """A knob's value written as the CLI's flag takes it, as its keyword takes it."""

def to_cv(corners: npt.NDArray[np.void]) -> npt.NDArray[np.float32]:
    """(N, 1, 2) float32 positions, as cv2.goodFeaturesToTrack returns."""
