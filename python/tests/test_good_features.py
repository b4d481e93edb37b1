"""good_features_to_track: cv2.goodFeaturesToTrack's contract (an (K, 1, 2)
float32 array, never None), its arguments as knobs, its errors. OpenCV is
not needed: the contract is written out here."""

from __future__ import annotations

import numpy as np
import pytest

import optcorner
from conftest import scene


def positions(corners: np.ndarray) -> np.ndarray:
    return np.stack([corners["x"], corners["y"]], axis=-1).astype(np.float32)[:, None, :]


def test_shape_and_dtype_are_opencvs(backend, image):
    out = optcorner.good_features_to_track(image, 5, 0.01, 3, backend=backend)
    assert isinstance(out, np.ndarray)
    assert out.dtype == np.float32 and out.ndim == 3 and out.shape == (5, 1, 2)
    # x is the column, y the row, inside the image.
    h, w = image.shape
    assert np.all((out[:, 0, 0] >= 0) & (out[:, 0, 0] <= w - 1))
    assert np.all((out[:, 0, 1] >= 0) & (out[:, 0, 1] <= h - 1))


def test_no_corners_is_an_empty_array_not_none(backend):
    out = optcorner.good_features_to_track(
        np.full((40, 50), 90, np.uint8), 10, 0.01, 5, backend=backend
    )
    assert out is not None
    assert out.shape == (0, 1, 2) and out.dtype == np.float32


def test_equals_the_detector_with_the_mapped_knobs(backend, image):
    out = optcorner.good_features_to_track(image, 7, 0.05, 4, backend=backend)
    expected = optcorner.Detector(
        backend, max_corners=7, threshold_relative=0.05, min_distance=4
    ).detect(image)
    assert len(expected) == 7
    np.testing.assert_array_equal(out, positions(expected))


@pytest.mark.parametrize("min_distance", [0, 0.5, 2.5, 6, 10, 40])
def test_min_distance_is_the_lists_spacing(reference, min_distance):
    image = scene(noise=8.0)
    out = optcorner.good_features_to_track(image, 0, 0.01, min_distance, backend="reference")
    expected = optcorner.Detector(
        "reference", threshold_relative=0.01, min_distance=min_distance
    ).detect(image)
    np.testing.assert_array_equal(out, positions(expected))


def test_listed_corners_are_at_least_min_distance_apart(reference):
    image = scene(noise=8.0)
    for min_distance in (2.5, 6):
        out = optcorner.good_features_to_track(image, 0, 0.01, min_distance, backend="reference")
        assert len(out) > 3
        xy = out[:, 0, :].astype(np.float64)
        d = np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1))
        d[np.arange(len(xy)), np.arange(len(xy))] = np.inf
        assert d.min() >= min_distance


def test_max_corners_zero_is_no_limit_as_in_opencv(reference, image):
    everything = optcorner.good_features_to_track(image, 0, 0.01, 3, backend="reference")
    expected = optcorner.Detector("reference", threshold_relative=0.01, nms_radius=3).detect(image)
    assert len(everything) == len(expected) > 7
    np.testing.assert_array_equal(everything, positions(expected))
    top = optcorner.good_features_to_track(image, 7, 0.01, 3, backend="reference")
    np.testing.assert_array_equal(top, everything[:7])


def test_mask_is_the_region_of_interest(reference, image):
    mask = np.zeros(image.shape, bool)
    mask[:, 64:] = True
    out = optcorner.good_features_to_track(image, 0, 0.01, 3, mask=mask, backend="reference")
    assert len(out) > 0 and np.all(out[:, 0, 0] >= 63.5)
    expected = optcorner.Detector("reference", threshold_relative=0.01, nms_radius=3).detect(
        image, mask.astype(np.uint8)
    )
    np.testing.assert_array_equal(out, positions(expected))
    # Positional, as OpenCV's fifth argument.
    np.testing.assert_array_equal(
        optcorner.good_features_to_track(image, 0, 0.01, 3, mask, backend="reference"), out
    )


def test_other_knobs_pass_through(reference, image):
    out = optcorner.good_features_to_track(
        image, 0, 0.01, 3, backend="reference", cell_size=32, max_per_cell=1
    )
    expected = optcorner.Detector(
        "reference", threshold_relative=0.01, nms_radius=3, cell_size=32, max_per_cell=1
    ).detect(image)
    np.testing.assert_array_equal(out, positions(expected))
    cells = {(int((x + 0.5) // 32), int((y + 0.5) // 32)) for x, y in out[:, 0, :]}
    assert len(cells) == len(out)


def test_repeated_calls_reuse_the_cached_detector(image):
    args = (image, 5, 0.02, 3)
    optcorner.good_features_to_track(*args, backend="reference")
    key = (
        "reference",
        "default",
        (("max_corners", 5), ("min_distance", 3.0), ("threshold_relative", 0.02)),
    )
    first = optcorner._cache[key]
    optcorner.good_features_to_track(*args, backend="reference")
    assert optcorner._cache[key] is first


@pytest.mark.parametrize(
    "args, error, words",
    [
        ((-1, 0.01, 5), ValueError, r"max_corners must be >= 0 .*got -1"),
        ((10.0, 0.01, 5), TypeError, "max_corners must be an int, got float"),
        ((True, 0.01, 5), TypeError, "max_corners must be an int, got bool"),
        (("10", 0.01, 5), TypeError, "max_corners must be an int, got str"),
        ((10, 0.0, 5), ValueError, r"quality_level must be in \(0, 1\].*got 0.0"),
        ((10, -0.1, 5), ValueError, "quality_level must be in"),
        ((10, 1.5, 5), ValueError, "quality_level must be in"),
        ((10, float("nan"), 5), ValueError, "quality_level must be in"),
        ((10, "0.01", 5), TypeError, "quality_level must be a number, got str"),
        ((10, 0.01, -1), ValueError, r"min_distance must be a finite number of px >= 0, got -1"),
        ((10, 0.01, float("inf")), ValueError, "min_distance must be a finite number"),
        ((10, 0.01, float("nan")), ValueError, "min_distance must be a finite number"),
        ((10, 0.01, None), TypeError, "min_distance must be a number, got NoneType"),
    ],
)
def test_bad_arguments_name_the_argument(image, args, error, words):
    with pytest.raises(error, match=words):
        optcorner.good_features_to_track(image, *args, backend="reference")


@pytest.mark.parametrize(
    "knobs, words",
    [
        ({"min_distance": 2}, "multiple values for argument .min_distance."),
        ({"threshold_relative": 0.1, "nms_radius": 2}, "sets threshold_relative"),
        ({"threshold_relative": 0.1}, "sets threshold_relative from its arguments"),
        ({"max_corners": 3}, "multiple values for argument .max_corners."),
        ({"blockSize": 3}, "no OpenCV keyword 'blockSize': it has no counterpart"),
        ({"useHarrisDetector": True}, "no OpenCV keyword 'useHarrisDetector'"),
        ({"minDistance": 3}, "its argument here is min_distance"),
        ({"half_sise": 3}, "half_sise"),
    ],
)
def test_knobs_that_clash_or_are_opencvs_are_refused(image, knobs, words):
    with pytest.raises(TypeError, match=words):
        optcorner.good_features_to_track(image, 10, 0.01, 3, backend="reference", **knobs)


def test_bad_images_and_masks_are_detects_errors(image):
    with pytest.raises(ValueError, match="mask has shape"):
        optcorner.good_features_to_track(
            image, 10, 0.01, 3, np.ones((5, 5), bool), backend="reference"
        )
    with pytest.raises(TypeError, match="got a numpy array of dtype bool"):
        optcorner.good_features_to_track(image.astype(bool), 10, 0.01, 3, backend="reference")
