"""The same image gives exactly the same corners (and parameters) from Python
as from the CLI's JSON, on both backends and for every kind of input."""

from __future__ import annotations

import json

import numpy as np
import pytest

import optcorner
from conftest import _missing, colour_scene, run_cli, scene, write_pnm


def cli_json(path, backend, *flags):
    out = run_cli("detect", str(path), "--backend", backend, "--format", "json", *flags)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def assert_same_corners(py: np.ndarray, cli: list) -> None:
    assert len(py) == len(cli)
    for got, want in zip(py, cli):
        for field in ("x", "y", "response"):
            # The CLI writes each f32 in the shortest form that reads back to it.
            assert got[field] == np.float32(want[field]), (field, got, want)
        assert int(got["type"]) == want["type"]
        assert optcorner.CORNER_TYPES[int(got["type"])] == want["type_name"]
        for field in ("opening_angle", "bisector"):
            if want[field] is None:
                assert np.isnan(got[field]), (field, got, want)
            else:
                assert got[field] == np.float32(want[field]), (field, got, want)


def expected_parameters(det: optcorner.Detector, used: dict) -> dict:
    params = det.config
    params["canny_thresholds_used"] = used
    return params


def colour_alpha() -> np.ndarray:
    rgb = colour_scene()
    alpha = np.random.default_rng(3).integers(0, 256, rgb.shape[:2] + (1,), dtype=np.uint8)
    return np.concatenate([rgb, alpha], axis=2)


IMAGES = {
    "grey8": lambda: scene(),
    "grey16": lambda: (scene().astype(np.uint16) * 251 + 17).astype(np.uint16),
    "rgb8": colour_scene,
    "rgba8": colour_alpha,
    "rgb16": lambda: colour_scene().astype(np.uint16) * 257,
}


@pytest.mark.parametrize("kind", sorted(IMAGES))
def test_python_equals_cli(tmp_path, backend, kind):
    image = IMAGES[kind]()
    path = tmp_path / f"{kind}.pnm"
    write_pnm(path, image)
    doc = cli_json(path, backend)
    det = optcorner.Detector(backend)
    corners, used = det.detect_with_thresholds(image)
    assert len(corners) > 3
    assert_same_corners(corners, doc["corners"])
    assert (doc["width"], doc["height"]) == (image.shape[1], image.shape[0])
    assert doc["parameters"] == expected_parameters(det, used)


@pytest.mark.parametrize(
    "knobs, flags",
    [
        (
            {"half_size": 3, "threshold_relative": 0.3, "max_corners": 5, "canny_low": 3},
            ["--half-size", "3", "--threshold-rel", "0.3", "--max-corners", "5", "--canny-low", "3"],
        ),
        (
            {"cone_reference": "paper", "zero_mean": False, "nms_radius": 1, "canny_low_ratio": 0.5},
            ["--cone-reference", "paper", "--zero-mean", "false", "--nms-radius", "1",
             "--canny-low-ratio", "0.5"],
        ),
        (
            {"angle_tolerance_degrees": 20, "refine_radius": 0, "border_margin": 8, "edge_radius": 1},
            ["--angle-tolerance", "20", "--refine-radius", "0", "--border-margin", "8",
             "--edge-radius", "1"],
        ),
        (
            {"cell_size": 24, "max_per_cell": 2, "max_corners": 9},
            ["--cell-size", "24", "--max-per-cell", "2", "--max-corners", "9"],
        ),
    ],  # fmt: skip
)
def test_knobs_equal_flags(tmp_path, knobs, flags):
    image = scene(seed=11)
    path = tmp_path / "scene.pgm"
    write_pnm(path, image)
    doc = cli_json(path, "reference", *flags)
    det = optcorner.Detector("reference", **knobs)
    corners, used = det.detect_with_thresholds(image)
    assert_same_corners(corners, doc["corners"])
    assert doc["parameters"] == expected_parameters(det, used)


def test_paper_preset_equals_cli(tmp_path, backend):
    image = scene(seed=5)
    path = tmp_path / "scene.pgm"
    write_pnm(path, image)
    doc = cli_json(path, backend, "--preset", "paper")
    det = optcorner.Detector.paper(backend)
    corners, used = det.detect_with_thresholds(image)
    assert_same_corners(corners, doc["corners"])
    assert doc["parameters"] == expected_parameters(det, used)
    assert used["noise_level"] is None


def _pillow():
    try:
        from PIL import Image, features
    except ImportError as e:
        _missing(f"Pillow is not installed ({e}): pip install pillow")
    return Image, features


def _photo_like() -> np.ndarray:
    """A colour scene with smooth shading, so that lossy codecs and colour
    conversion change many pixels (a JPEG of it decodes differently in
    Pillow than in the CLI)."""
    rgb = colour_scene().astype(np.float64)
    y, x = np.mgrid[0 : rgb.shape[0], 0 : rgb.shape[1]]
    rgb += (x[..., None] * 0.3 + y[..., None] * 0.2) * np.array([1.0, 0.5, -0.4])
    return np.clip(np.rint(rgb), 0, 255).astype(np.uint8)


def _write(Image, path, kind):
    """Writes `kind` (format-mode) with Pillow."""
    photo = _photo_like()
    exif = Image.Exif()
    exif[0x0112] = 6  # displayed turned 90° clockwise
    if kind == "png-L":
        Image.fromarray(scene()).save(path)
    elif kind == "png-RGB":
        Image.fromarray(photo).save(path)
    elif kind == "png-I;16":
        Image.fromarray((scene().astype(np.uint16) * 251 + 17).astype(np.uint16)).save(path)
    elif kind == "jpeg-RGB":
        Image.fromarray(photo).save(path, quality=80)
    elif kind == "jpeg-L":
        Image.fromarray(scene()).save(path, quality=80)
    elif kind == "jpeg-exif":
        Image.fromarray(photo).save(path, quality=90, exif=exif)
    elif kind == "tiff-RGB":
        Image.fromarray(photo).save(path)
    elif kind == "tiff-F":
        Image.fromarray(scene().astype(np.float32) / 255 + 0.01).save(path)  # mode F
    elif kind == "tiff-I;16":
        Image.fromarray((scene().astype(np.uint16) * 257).astype(np.uint16)).save(path)
    elif kind == "bmp-RGB":
        Image.fromarray(photo).save(path)
    elif kind == "webp-RGB":
        Image.fromarray(photo).save(path, quality=80)
    elif kind == "webp-lossless":
        Image.fromarray(photo).save(path, lossless=True)
    else:
        raise AssertionError(kind)


FORMATS = [
    "png-L", "png-RGB", "png-I;16", "jpeg-RGB", "jpeg-L", "jpeg-exif", "tiff-RGB", "tiff-F",
    "tiff-I;16", "bmp-RGB", "webp-RGB", "webp-lossless",
]  # fmt: skip
SUFFIX = {"png": "png", "jpeg": "jpg", "tiff": "tif", "bmp": "bmp", "webp": "webp"}


@pytest.mark.parametrize("kind", FORMATS)
def test_imread_gives_the_clis_corners(tmp_path, backend, kind):
    """`detect(imread(path))` is the CLI's `detect path`, every field, for
    each format the CLI reads (Pillow writes the files)."""
    Image, features = _pillow()
    if kind.startswith("webp") and not features.check("webp"):
        _missing("this Pillow cannot write WebP")
    path = tmp_path / f"image.{SUFFIX[kind.split('-')[0]]}"
    _write(Image, path, kind)
    doc = cli_json(path, backend)
    pixels, orientation = optcorner.imread(path, return_orientation=True)
    assert pixels.ndim == 2
    assert (doc["width"], doc["height"], doc["orientation"]) == (
        pixels.shape[1],
        pixels.shape[0],
        orientation,
    )
    expected_dtype = {"png-I;16": np.uint16, "tiff-I;16": np.uint16, "tiff-F": np.float32}
    assert pixels.dtype == expected_dtype.get(kind, np.uint8)
    if kind == "jpeg-exif":
        assert orientation == 6 and pixels.shape == (128, 96)
    det = optcorner.Detector(backend)
    corners, used = det.detect_with_thresholds(pixels)
    assert len(corners) > 3
    assert_same_corners(corners, doc["corners"])
    assert doc["parameters"] == expected_parameters(det, used)
    # imdecode of the bytes is the same array.
    again = optcorner.imdecode(path.read_bytes())
    assert again.dtype == pixels.dtype and np.array_equal(again, pixels)



@pytest.mark.parametrize("kind", ["grey8", "grey16"])
def test_detect_record_is_the_clis_record(tmp_path, backend, kind):
    image = IMAGES[kind]()
    path = tmp_path / f"{kind}.pnm"
    write_pnm(path, image)
    out = run_cli("detect", str(path), "--backend", backend, "--max-corners", "7")
    assert out.returncode == 0, out.stderr
    want = json.loads(out.stdout)
    det = optcorner.Detector(backend, max_corners=7)
    got = det.detect_record(image, str(path))
    assert len(got["corners"]) == 7
    assert got == want
