"""A region of interest (``mask=``): no corner where it is 0, an all-allowed
mask changes nothing, bool and uint8 are accepted, a wrong shape or dtype
raises naming it, and Python equals the CLI's ``--mask``."""

from __future__ import annotations

import json

import numpy as np
import pytest

import optcorner
from conftest import colour_scene, run_cli, scene, write_pnm


def right_half(image: np.ndarray) -> np.ndarray:
    mask = np.zeros(image.shape[:2], bool)
    mask[:, image.shape[1] // 2 :] = True
    return mask


def on_masked(corners: np.ndarray, mask: np.ndarray) -> np.ndarray:
    h, w = mask.shape
    cols = np.clip(np.round(corners["x"]).astype(int), 0, w - 1)
    rows = np.clip(np.round(corners["y"]).astype(int), 0, h - 1)
    return corners[~mask[rows, cols].astype(bool)]


def test_no_corner_where_the_mask_is_zero(backend):
    det = optcorner.Detector(backend)
    image = scene()
    mask = right_half(image)
    unmasked = det.detect(image)
    masked = det.detect(image, mask=mask)
    assert len(on_masked(unmasked, mask)) > 0, "the check needs corners on the masked side"
    assert len(masked) > 0
    assert len(on_masked(masked, mask)) == 0, masked


def test_an_all_allowed_mask_gives_the_unmasked_corners(backend):
    det = optcorner.Detector(backend)
    image = scene(seed=3)
    want = det.detect(image)
    for mask in (np.ones(image.shape, bool), np.full(image.shape, 3, np.uint8)):
        np.testing.assert_array_equal(det.detect(image, mask=mask), want)
        got, used = det.detect_with_thresholds(image, mask=mask)
        np.testing.assert_array_equal(got, want)
        assert used == det.detect_with_thresholds(image)[1]


def test_bool_uint8_strided_and_list_masks_agree():
    det = optcorner.Detector("reference")
    image = scene()
    mask = right_half(image)
    want = det.detect(image, mask=mask)
    wide = np.zeros((image.shape[0], image.shape[1] * 2), np.uint8)
    wide[:, ::2] = mask * 200
    for other in (mask.astype(np.uint8) * 255, wide[:, ::2], np.asfortranarray(mask), mask.tolist()):
        np.testing.assert_array_equal(det.detect(image, mask=other), want)


def test_a_colour_image_takes_a_mask_of_its_height_and_width():
    det = optcorner.Detector("reference")
    image = colour_scene()
    mask = right_half(image)
    masked = det.detect(image, mask=mask)
    assert len(masked) > 0 and len(on_masked(masked, mask)) == 0


def test_the_module_level_detect_takes_a_mask():
    image = scene()
    mask = right_half(image)
    want = optcorner.Detector("reference", nms_radius=2).detect(image, mask=mask)
    got = optcorner.detect(image, backend="reference", nms_radius=2, mask=mask)
    np.testing.assert_array_equal(got, want)
    # The mask is an input: the cached detector serves unmasked calls too.
    np.testing.assert_array_equal(
        optcorner.detect(image, backend="reference", nms_radius=2),
        optcorner.Detector("reference", nms_radius=2).detect(image),
    )


def test_a_wrong_shape_is_a_value_error_naming_both_shapes():
    det = optcorner.Detector("reference")
    image = scene()  # (96, 128)
    for bad in (np.ones((95, 128), bool), np.ones((128, 96), bool), np.ones((96, 128, 1), bool)):
        with pytest.raises(ValueError) as e:
            det.detect(image, mask=bad)
        message = str(e.value)
        assert str(bad.shape) in message and "(96, 128)" in message, message


def test_a_wrong_dtype_is_a_type_error_naming_it():
    det = optcorner.Detector("reference")
    image = scene()
    for bad, name in ((np.ones(image.shape, np.float32), "float32"), (np.ones(image.shape, np.int64), "int64")):
        with pytest.raises(TypeError, match=name):
            det.detect(image, mask=bad)


def test_python_equals_the_cli_with_a_mask(tmp_path, backend):
    image = scene(seed=5)
    mask = np.zeros(image.shape, np.uint8)
    mask[20:80, 30:110] = 255
    write_pnm(tmp_path / "x.pgm", image)
    write_pnm(tmp_path / "roi.pgm", mask)
    out = run_cli(
        "detect", str(tmp_path / "x.pgm"), "--mask", str(tmp_path / "roi.pgm"),
        "--backend", backend, "--format", "json",
    )
    assert out.returncode == 0, out.stderr
    cli = json.loads(out.stdout)["corners"]
    py = optcorner.Detector(backend).detect(image, mask=mask)
    assert len(py) == len(cli) > 0
    for got, want in zip(py, cli):
        for field in ("x", "y", "response"):
            assert got[field] == np.float32(want[field]), (field, got, want)
