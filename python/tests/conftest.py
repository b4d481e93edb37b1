"""Shared fixtures: the detectors of both backends, test images, the CLI.

Without a GPU adapter the GPU tests skip, except under CI (``CI`` set to
anything but empty, ``0`` or ``false``, as the Rust tests read it), where
they fail.
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import optcorner

REPO = Path(__file__).resolve().parents[2]


def under_ci() -> bool:
    value = os.environ.get("CI")
    if value is None:
        return False
    value = value.strip()
    return not (value == "" or value == "0" or value.lower() == "false")


def _missing(what: str) -> None:
    if under_ci():
        pytest.fail(f"{what} (under CI this fails instead of skipping)")
    pytest.skip(what)


_gpu_cache: dict = {}


@pytest.fixture(scope="session")
def gpu() -> optcorner.Detector:
    """A default GPU detector, or a skip (a failure under CI)."""
    if "detector" not in _gpu_cache:
        try:
            _gpu_cache["detector"] = optcorner.Detector("gpu")
        except optcorner.NoAdapterError as e:
            _gpu_cache["detector"] = e
    detector = _gpu_cache["detector"]
    if isinstance(detector, Exception):
        _missing(f"no GPU adapter: {detector}")
    return detector


@pytest.fixture(scope="session")
def reference() -> optcorner.Detector:
    return optcorner.Detector("reference")


@pytest.fixture(params=["reference", "gpu"])
def backend(request) -> str:
    """Each backend's name; "gpu" only where an adapter is found."""
    if request.param == "gpu":
        request.getfixturevalue("gpu")
    return request.param


def scene(height: int = 96, width: int = 128, seed: int = 7, noise: float = 4.0) -> np.ndarray:
    """A grey uint8 scene with corners of several types: a bright square, a
    dark triangle, an L-shaped block, some noise."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:height, 0:width]
    image = np.full((height, width), 60.0)
    image[(y >= 15) & (y < 45) & (x >= 15) & (x < 50)] = 190.0
    image[(y >= 55) & (x >= 20) & (x - 20 < (y - 55) * 1.3) & (y < 85)] = 20.0
    image[(y >= 20) & (y < 70) & (x >= 75) & (x < 90)] = 220.0
    image[(y >= 55) & (y < 70) & (x >= 75) & (x < 115)] = 220.0
    image += rng.normal(0.0, noise, image.shape)
    return np.clip(np.rint(image), 0, 255).astype(np.uint8)


def colour_scene(height: int = 96, width: int = 128) -> np.ndarray:
    """An RGB uint8 scene whose channels differ."""
    grey = scene(height, width).astype(np.int32)
    rgb = np.stack([grey, (grey * 3 // 4 + 30) % 256, 255 - grey], axis=-1)
    return rgb.astype(np.uint8)


@pytest.fixture
def image() -> np.ndarray:
    return scene()


def write_pnm(path: Path, array: np.ndarray) -> None:
    """A PGM (grey), PPM (RGB) or PAM (RGBA) file of a uint8 or uint16 array,
    which the CLI reads."""
    maxval = 255 if array.dtype == np.uint8 else 65535
    data = array.astype(">u2").tobytes() if maxval == 65535 else array.tobytes()
    h, w = array.shape[:2]
    if array.ndim == 2:
        header = f"P5\n{w} {h}\n{maxval}\n"
    elif array.shape[2] == 3:
        header = f"P6\n{w} {h}\n{maxval}\n"
    else:
        header = (
            f"P7\nWIDTH {w}\nHEIGHT {h}\nDEPTH 4\nMAXVAL {maxval}\n"
            "TUPLTYPE RGB_ALPHA\nENDHDR\n"
        )
    path.write_bytes(header.encode() + data)


def cli_path() -> Path:
    path = Path(os.environ.get("OPTCORNER_CLI", REPO / "target" / "debug" / "optcorner"))
    if not path.exists():
        _missing(f"the CLI binary {path} is not built (cargo build; or set OPTCORNER_CLI)")
    return path


def run_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(cli_path()), *args], cwd=REPO, capture_output=True, text=True, timeout=300
    )
