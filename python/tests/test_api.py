"""The package's API: detectors, corners as structured arrays, the config."""

from __future__ import annotations

import math

import numpy as np
import pytest

import optcorner
from conftest import scene

FIELDS = ("x", "y", "response", "type", "opening_angle", "bisector")


def square(size: int = 64, lo: int = 50, hi: int = 200) -> np.ndarray:
    image = np.full((size, size), lo, np.uint8)
    image[20:45, 20:45] = hi
    return image


def test_square_gives_four_corners_of_distinct_types(backend):
    corners = optcorner.Detector(backend).detect(square())
    assert corners.dtype.names == FIELDS
    assert corners.dtype == optcorner.CORNER_DTYPE
    assert len(corners) == 4
    assert len(set(corners["type"].tolist())) == 4
    assert all(1 <= t <= 12 for t in corners["type"])
    for x, y in [(20, 20), (44, 20), (20, 44), (44, 44)]:
        d = np.hypot(corners["x"] - x, corners["y"] - y)
        assert d.min() < 1.5, (x, y, corners)
    # A square's corners are right angles, bisectors diagonal.
    assert np.all(np.abs(corners["opening_angle"] - 90) < 10)


def test_strongest_first(backend, image):
    corners = optcorner.Detector(backend).detect(image)
    assert len(corners) > 4
    assert np.all(np.diff(corners["response"]) <= 0)


def test_backends_agree_on_a_scene(gpu, reference, image):
    a, b = gpu.detect(image), reference.detect(image)
    assert len(a) == len(b)
    for ca in a:
        d = np.hypot(b["x"] - ca["x"], b["y"] - ca["y"])
        j = int(d.argmin())
        assert d[j] < 0.05 and b["type"][j] == ca["type"]


def test_absent_angles_are_nan(reference):
    # Without refinement no angle is measured.
    corners = optcorner.Detector("reference", refine_radius=0).detect(square())
    assert len(corners) == 4
    assert np.all(np.isnan(corners["opening_angle"])) and np.all(np.isnan(corners["bisector"]))
    with_angles = reference.detect(square())
    assert not np.any(np.isnan(with_angles["opening_angle"]))


def test_corner_types_table():
    assert sorted(optcorner.CORNER_TYPES) == list(range(1, 13))
    assert optcorner.CORNER_TYPES[1] == "quadrant-I"


def test_detect_many_equals_detect(backend):
    det = optcorner.Detector(backend)
    images = [scene(seed=s) for s in range(3)] + [scene(50, 70, seed=9)]
    many = det.detect_many(images)
    assert len(many) == len(images)
    for got, image in zip(many, images):
        np.testing.assert_array_equal(got, det.detect(image))
    assert det.detect_many([]) == []


def test_detect_many_names_the_bad_image(reference):
    with pytest.raises(ValueError, match="image 1"):
        reference.detect_many([square(), np.zeros((0, 3), np.uint8)])
    with pytest.raises(TypeError, match="image 0"):
        reference.detect_many([np.zeros((4, 4), complex)])


def test_module_detect_caches_one_detector_per_knob_set():
    a = optcorner.detect(square(), backend="reference", max_corners=2)
    assert len(a) == 2
    np.testing.assert_array_equal(a, optcorner.Detector("reference", max_corners=2).detect(square()))
    key = ("reference", "default", (("max_corners", 2),))
    first = optcorner._cache[key]
    optcorner.detect(square(), backend="reference", max_corners=2)
    assert optcorner._cache[key] is first


def test_to_cv():
    corners = optcorner.Detector("reference").detect(square())
    cv = optcorner.to_cv(corners)
    assert cv.shape == (4, 1, 2) and cv.dtype == np.float32
    np.testing.assert_array_equal(cv[:, 0, 0], corners["x"])
    np.testing.assert_array_equal(cv[:, 0, 1], corners["y"])
    assert optcorner.to_cv(corners[:0]).shape == (0, 1, 2)
    with pytest.raises(TypeError):
        optcorner.to_cv(np.zeros((3, 2)))


def test_max_corners_keeps_the_strongest(backend, image):
    det = optcorner.Detector(backend)
    all_corners = det.detect(image)
    top = optcorner.Detector(backend, max_corners=3).detect(image)
    np.testing.assert_array_equal(top, all_corners[:3])


def test_detect_with_info_says_what_ended_the_list(backend, image):
    detector = optcorner.Detector(backend, max_corners=5)
    corners, info = detector.detect_with_info(image)
    np.testing.assert_array_equal(corners, detector.detect(image))
    assert info["canny_thresholds_used"] == detector.detect_with_thresholds(image)[1]
    counts = info["counts"]
    assert counts["listed"] == len(corners) == 5
    assert counts["limit"] == "max_corners"
    assert counts["max_corners"] == 5 and counts["threshold_relative"] == 0.01
    assert counts["passed"] >= counts["spaced"] >= counts["spread"] > 5
    corners, info = optcorner.Detector(backend).detect_with_info(image)
    counts = info["counts"]
    assert counts["limit"] == "passed" and counts["threshold_relative"] == 0.3
    assert counts["listed"] == counts["spread"] == len(corners)


def test_config_is_the_cli_parameters_object():
    config = optcorner.Detector("reference").config
    assert list(config) == list(optcorner.KNOBS)
    assert config == {
        "half_size": 2, "z": 0.2, "cone_reference": "symmetric", "zero_mean": True,
        "threshold_relative": None, "threshold_absolute": 0.0, "canny_sigma": 1.0,
        "canny_thresholds": "adaptive", "canny_low": None, "canny_high": None,
        "canny_noise_multiple": 5.0, "canny_contrast_fraction": 0.2, "canny_low_ratio": 0.4,
        "edge_radius": 2, "angle_tolerance_degrees": 10.0, "edge_gate": False,
        "angle_gate": False, "evidence_weight": 0.9, "evidence_sigma": 1.5,
        "evidence_noise_multiple": 2.0, "evidence_min_ratio": 0.05, "nms_radius": 3,
        "min_distance": None,
        "border_margin": 4, "refine_radius": 5, "cell_size": None, "max_per_cell": 1,
        "max_corners": None, "tile_size": None,
    }  # fmt: skip


def test_config_round_trips_as_knobs():
    det = optcorner.Detector("reference", half_size=3, canny_low=2, cell_size=16)
    again = optcorner.Detector("reference", **det.config)
    assert again.config == det.config


def test_paper_preset():
    paper = optcorner.Detector.paper("reference").config
    assert paper["half_size"] == 4 and paper["cone_reference"] == "paper"
    assert paper["zero_mean"] is False and paper["nms_radius"] == 0
    assert paper["canny_thresholds"] == "absolute"
    assert (paper["canny_low"], paper["canny_high"]) == (4.0, 10.0)
    tweaked = optcorner.Detector.paper("reference", nms_radius=2).config
    assert tweaked["nms_radius"] == 2 and tweaked["half_size"] == 4
    assert optcorner.Detector("reference", preset="paper").config == paper


def test_every_knob_sets_its_field():
    knobs = dict(
        half_size=3,
        z=0.3,
        cone_reference="paper",
        zero_mean=False,
        threshold_relative=0.25,
        threshold_absolute=1.5,
        canny_sigma=1.5,
        canny_thresholds="absolute",
        canny_low=2.0,
        canny_high=8.5,
        edge_radius=1,
        angle_tolerance_degrees=12.5,
        nms_radius=2,
        border_margin=6,
        refine_radius=4,
        cell_size=20,
        max_per_cell=3,
        max_corners=10,
        tile_size=64,
    )
    c = optcorner.Detector("reference", **knobs).config
    assert {k: c[k] for k in knobs} == knobs
    adaptive = optcorner.Detector(
        "reference", canny_noise_multiple=3, canny_contrast_fraction=0.1, canny_low_ratio=0.5
    ).config
    assert (
        adaptive["canny_noise_multiple"],
        adaptive["canny_contrast_fraction"],
        adaptive["canny_low_ratio"],
    ) == (3.0, 0.1, 0.5)
    # One absolute threshold takes the other from the paper's pair, as the CLI's flags do.
    assert optcorner.Detector("reference", canny_high=20).config["canny_low"] == 4.0
    assert optcorner.Detector("reference", tile_size="auto").config["tile_size"] is None
    assert optcorner.Detector("reference", half_size=np.int64(3)).config["half_size"] == 3
    assert optcorner.Detector("reference", zero_mean=np.False_).config["zero_mean"] is False
    assert optcorner.Detector("reference", max_corners="none").config["max_corners"] is None
    assert optcorner.Detector("reference", max_corners="all").config["max_corners"] is None
    # Unsetting one rule's knob picks the other rule, as in the CLI.
    assert optcorner.Detector.paper("reference", canny_low=None).config["canny_thresholds"] == "adaptive"


def test_knobs_are_the_librarys_table_and_the_stubs():
    """KNOBS comes from the library's table; the .pyi stub types each knob
    (Detector's keywords and the Parameters TypedDict), and must not drift."""
    import ast
    import pathlib

    assert optcorner.KNOBS[:3] == ("half_size", "z", "cone_reference")
    assert len(optcorner.KNOBS) == len(set(optcorner.KNOBS)) == 29
    stub = ast.parse((pathlib.Path(optcorner.__file__).parent / "__init__.pyi").read_text())
    classes = {n.name: n for n in stub.body if isinstance(n, ast.ClassDef)}
    typed = [n.target.id for n in classes["Parameters"].body if isinstance(n, ast.AnnAssign)]
    assert tuple(typed) == optcorner.KNOBS
    init = next(
        n for n in classes["Detector"].body if isinstance(n, ast.FunctionDef) and n.name == "__init__"
    )
    keywords = [a.arg for a in init.args.kwonlyargs if a.arg != "preset"]
    assert tuple(keywords) == optcorner.KNOBS
    for name in optcorner.KNOBS:
        assert name in optcorner.__doc__, name


@pytest.mark.parametrize(
    "knobs, error, words",
    [
        ({"half_sise": 2}, TypeError, "unknown knob 'half_sise'|unknown knob \"half_sise\""),
        ({"half_size": 0}, ValueError, "half_size"),
        ({"half_size": 40}, ValueError, "half_size"),
        ({"half_size": 2.0}, TypeError, "half_size must be an int"),
        ({"half_size": True}, TypeError, "half_size must be an int"),
        ({"half_size": -1}, ValueError, "half_size"),
        ({"z": float("nan")}, ValueError, "invalid z: must be a number in"),
        ({"z": "big"}, TypeError, "z must be a number"),
        ({"cone_reference": "round"}, ValueError, "cone_reference"),
        ({"zero_mean": "yes"}, TypeError, "zero_mean must be a bool"),
        ({"z": np.True_}, TypeError, "z must be a number"),
        ({"half_size": 10**30}, ValueError, "half_size"),
        ({"z": 10**400}, ValueError, "invalid z"),
        ({"threshold_relative": 1.5}, ValueError, r"invalid threshold_relative: must be a number in \[0, 1\]"),
        ({"threshold_absolute": float("inf")}, ValueError, "threshold_absolute"),
        ({"canny_sigma": 0}, ValueError, "sigma"),
        ({"canny_low": 12}, ValueError, "canny_low 12 must be ≤ canny_high 10"),
        ({"canny_thresholds": "absolute", "canny_low_ratio": 0.3}, ValueError, "canny_low_ratio"),
        ({"cell_size": 0}, ValueError, "cell_size"),
        ({"max_per_cell": 0}, ValueError, "max_per_cell"),
        ({"canny_low": 2, "canny_noise_multiple": 3}, ValueError, "canny_noise_multiple"),
        ({"canny_low_ratio": 2}, ValueError, "canny_low_ratio"),
        ({"edge_radius": 17}, ValueError, "edge_radius"),
        ({"angle_tolerance_degrees": 90}, ValueError, "angle_tolerance_degrees"),
        ({"nms_radius": 99}, ValueError, "nms_radius"),
        ({"refine_radius": 99}, ValueError, "refine_radius"),
        ({"max_corners": 0}, ValueError, "max_corners"),
        ({"tile_size": 8}, ValueError, "tile_size"),
        ({"tile_size": "big"}, TypeError, "tile_size"),
    ],
)
def test_bad_knobs_name_the_knob(knobs, error, words):
    with pytest.raises(error, match=words):
        optcorner.Detector("reference", **knobs)


def test_bad_backend_and_preset():
    with pytest.raises(ValueError, match="backend"):
        optcorner.Detector("cuda")
    with pytest.raises(ValueError, match="preset"):
        optcorner.Detector("reference", preset="fast")


def test_gpu_tiles_give_the_same_corners(gpu, image):
    tiled = optcorner.Detector("gpu", tile_size=48).detect(image)
    np.testing.assert_array_equal(tiled, gpu.detect(image))


def test_repr_and_backend(reference):
    assert reference.backend == "reference"
    assert "reference" in repr(reference)
    assert "max_corners=3" in repr(optcorner.Detector("reference", max_corners=3))


def test_adaptive_thresholds_repeat_as_absolute(reference, image):
    corners, used = reference.detect_with_thresholds(image)
    assert set(used) == {"low", "high", "noise_level"}
    assert used["noise_level"] is not None and used["low"] <= used["high"]
    again = optcorner.Detector("reference", canny_low=used["low"], canny_high=used["high"])
    np.testing.assert_array_equal(again.detect(image), corners)
    assert not math.isnan(used["high"])


@pytest.mark.parametrize(
    "name, text, value",
    [
        ("half_size", "3", 3),
        ("half-size", "3", 3),
        ("z", "0.25", 0.25),
        ("zero_mean", "false", False),
        ("cone_reference", "paper", "paper"),
        ("tile_size", "auto", None),
        ("max_corners", "all", None),
        ("angle_tolerance", "12", 12.0),
    ],
)
def test_parse_knob_reads_flag_text(name, text, value):
    got = optcorner.parse_knob(name, text)
    assert got == value and type(got) is type(value)


@pytest.mark.parametrize("name, text", [("half_size", "x"), ("half_size", "0"), ("nope", "1")])
def test_parse_knob_refuses_bad_text(name, text):
    with pytest.raises(ValueError, match=name.replace("-", "_")):
        optcorner.parse_knob(name, text)
