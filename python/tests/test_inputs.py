"""What images are accepted, how they are read, and what is refused."""

from __future__ import annotations

import numpy as np
import pytest

import optcorner
from conftest import colour_scene, scene


def same(a: np.ndarray, b: np.ndarray) -> None:
    np.testing.assert_array_equal(a, b)


def test_pixel_types_on_one_scale(reference):
    # u8, u16 (x 257) and f32 (/ 255) of one image are the same grey levels.
    u8 = scene()
    base = reference.detect(u8)
    same(reference.detect(u8.astype(np.uint16) * 257), base)
    f32 = reference.detect(u8.astype(np.float32) / 255)
    assert len(f32) == len(base)
    np.testing.assert_allclose(f32["x"], base["x"], atol=1e-3)


def test_float64_and_float16_become_float32(reference):
    f = scene().astype(np.float64) / 255
    same(reference.detect(f), reference.detect(f.astype(np.float32)))
    h = f.astype(np.float16)
    same(reference.detect(h), reference.detect(h.astype(np.float32)))


def test_byte_order_is_honoured(reference):
    u16 = scene().astype(np.uint16) * 257
    same(reference.detect(u16.astype(">u2")), reference.detect(u16))
    f = u16.astype(np.float32) / 65535
    same(reference.detect(f.astype(">f4")), reference.detect(f))


@pytest.mark.parametrize(
    "make",
    [
        lambda a: a[:, ::-1].copy()[:, ::-1],  # a copy's view, reversed columns
        lambda a: np.asfortranarray(a),
        lambda a: np.repeat(np.repeat(a, 2, 0), 2, 1)[::2, ::2],
        lambda a: np.ascontiguousarray(a.T).T,
    ],
    ids=["reversed", "fortran", "strided", "transposed"],
)
def test_any_strides_read_as_the_logical_image(reference, make):
    image = scene()
    view = make(image)
    assert np.array_equal(view, image)
    same(reference.detect(view), reference.detect(image))


def test_strided_colour(reference):
    rgb = colour_scene()
    same(reference.detect(np.asfortranarray(rgb)), reference.detect(rgb))
    rgba = np.concatenate([rgb, np.full(rgb.shape[:2] + (1,), 7, np.uint8)], axis=2)
    same(reference.detect(rgba[:, ::-1][:, ::-1]), reference.detect(rgba))


def test_colour_uses_rec709_luma_and_ignores_alpha(reference):
    rgb = colour_scene()
    # Rounded Rec. 709 luma, as the CLI's decoder (the image crate) gives it.
    luma = np.rint(rgb.astype(np.float64) @ [0.2126, 0.7152, 0.0722]).astype(np.uint8)
    same(reference.detect(rgb), reference.detect(luma))
    alpha = np.random.default_rng(1).integers(0, 256, rgb.shape[:2] + (1,), dtype=np.uint8)
    same(reference.detect(np.concatenate([rgb, alpha], axis=2)), reference.detect(luma))
    same(reference.detect(luma[:, :, None]), reference.detect(luma))


def test_float_colour(reference):
    rgb = colour_scene().astype(np.float32) / 255
    luma = (0.2126 * rgb[..., 0].astype(np.float64) + 0.7152 * rgb[..., 1] + 0.0722 * rgb[..., 2]).astype(
        np.float32
    )
    a, b = reference.detect(rgb), reference.detect(luma)
    assert len(a) == len(b)
    np.testing.assert_allclose(a["x"], b["x"], atol=1e-3)


def test_nan_and_inf_count_as_zero(backend):
    det = optcorner.Detector(backend)
    f = scene().astype(np.float32) / 255
    f[10:14, 60:64] = 0
    holes = f.copy()
    holes[10:12, 60:64] = np.nan
    holes[12:14, 60:64] = np.inf
    same(det.detect(holes), det.detect(f))


def test_lists_are_read_as_arrays(reference):
    # Floats (0-1) are accepted; Python ints (int64) are refused as ambiguous.
    image = scene(40, 40).astype(np.float32) / 255
    same(reference.detect(image.tolist()), reference.detect(image))
    with pytest.raises(TypeError, match="int64"):
        reference.detect([[1, 2], [3, 4]])


@pytest.mark.parametrize(
    "image, error, words",
    [
        (np.zeros(10, np.uint8), ValueError, "2-D"),
        (np.zeros((2, 3, 4, 5), np.uint8), ValueError, "2-D"),
        (np.zeros((8, 8, 2), np.uint8), ValueError, r"\(H, W, 1\|3\|4\)"),
        (np.zeros((0, 8), np.uint8), ValueError, "empty"),
        (np.zeros((8, 0, 3), np.uint8), ValueError, "empty"),
        (np.zeros((8, 8), complex), TypeError, "complex"),
        (np.zeros((8, 8), object), TypeError, "object"),
        (np.zeros((8, 8), bool), TypeError, "bool"),
        (np.zeros((8, 8), np.int64), TypeError, "int64"),
        (np.zeros((8, 8), np.uint32), TypeError, "uint32"),
        (np.zeros((8, 8), "U3"), TypeError, "str"),
        ([[1, 2], [3]], TypeError, "numpy array"),
        ("picture.png", TypeError, "str"),
    ],
)
def test_bad_images_say_what_is_wrong(reference, image, error, words):
    with pytest.raises(error, match=words):
        reference.detect(image)


def test_bad_images_on_the_gpu(gpu):
    with pytest.raises(ValueError, match="empty"):
        gpu.detect(np.zeros((0, 0), np.float32))
    with pytest.raises(TypeError, match="complex"):
        gpu.detect(np.zeros((4, 4), np.complex64))


def test_tiny_images(backend):
    det = optcorner.Detector(backend)
    for shape in [(1, 1), (1, 17), (7, 31)]:
        assert len(det.detect(np.full(shape, 100, np.uint8))) == 0


def test_the_input_is_not_modified(reference):
    image = scene()
    before = image.copy()
    image.setflags(write=False)
    reference.detect(image)
    same(image, before)
