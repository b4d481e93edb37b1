"""The same image gives exactly the same corners (and parameters) from Python
as from the CLI's JSON, on both backends and for every kind of input."""

from __future__ import annotations

import json

import numpy as np
import pytest

import optcorner
from conftest import colour_scene, run_cli, scene, write_pnm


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
