"""python/examples/dask_detect.py on a Dask LocalCluster started here gives,
for each image, exactly the CLI's JSON line for it, one detector per
worker, and an error row for each file that cannot be read.

Needs dask's distributed scheduler, and Pillow to write the JPEG (test.sh
installs both); without them this skips, except under CI, where it fails."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import REPO, _missing, colour_scene, run_cli, scene, write_pnm

SCRIPT = REPO / "python" / "examples" / "dask_detect.py"


@pytest.fixture(scope="module")
def cluster():
    """Two single-threaded worker processes, shared by this module's runs."""
    try:
        import distributed
    except ImportError as e:
        _missing(f'dask\'s distributed scheduler is missing ({e}): pip install "dask[distributed]"')
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        scheduler_port=0,
    ) as c:
        yield c


@pytest.fixture(scope="module")
def images(tmp_path_factory) -> Path:
    """Four good images (an 8-bit grey PNG, a 16-bit grey PGM, an 8-bit
    colour PPM, a colour JPEG turned by its EXIF orientation), a truncated
    PNG, and a file that is not an image by name."""
    try:
        from PIL import Image
    except ImportError as e:
        _missing(f"Pillow is not installed ({e}): pip install pillow")
    folder = tmp_path_factory.mktemp("images")
    shutil.copy(REPO / "examples" / "data" / "blocks.png", folder / "a_blocks.png")
    grey16 = (scene(seed=3).astype(np.uint16) * 251 + 17).astype(np.uint16)
    write_pnm(folder / "b_grey16.pgm", grey16)
    write_pnm(folder / "c_colour.ppm", colour_scene())
    data = (REPO / "examples" / "data" / "blocks.png").read_bytes()
    (folder / "d_broken.png").write_bytes(data[: len(data) // 2])
    (folder / "notes.txt").write_text("not an image\n")
    exif = Image.Exif()
    exif[0x0112] = 6
    Image.fromarray(colour_scene()).save(folder / "e_photo.jpg", quality=85, exif=exif)
    return folder


def run_script(cluster, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(SCRIPT), *args, "--scheduler", cluster.scheduler_address],
        capture_output=True,
        text=True,
        timeout=300,
    )


def read_rows(path: Path) -> list:
    return [json.loads(line) for line in path.read_text().splitlines()]


def cli_rows(*args: str) -> tuple:
    out = run_cli("detect", *args, "--format", "jsonl", "-q")
    return [json.loads(line) for line in out.stdout.splitlines()], out


def worker_statuses(cluster) -> list:
    import distributed

    with distributed.Client(cluster) as client:
        found = client.run(lambda dask_worker: dask_worker.plugins["optcorner-detector"].status())
    return list(found.values())


def assert_rows_equal_cli(rows: list, cli: list) -> None:
    good = [r for r in rows if "error" not in r]
    assert [r["image"] for r in good] == [r["image"] for r in cli]
    for got, want in zip(good, cli):
        assert len(got["corners"]) > 3, got["image"]
        # Every field, the corners' f32 values included, exactly.
        assert got == want, got["image"]


def test_folder_rows_equal_cli(cluster, images, backend, tmp_path):
    out = tmp_path / "corners.jsonl"
    run = run_script(cluster, str(images), "--backend", backend, "--out", str(out))
    assert run.returncode == 1, run.stderr  # the broken file
    rows = read_rows(out)
    names = [os.path.basename(r["image"]) for r in rows]
    assert names == ["a_blocks.png", "b_grey16.pgm", "c_colour.ppm", "d_broken.png", "e_photo.jpg"]
    # The JPEG is decoded by the CLI's decoder too, its orientation applied.
    assert (rows[4]["orientation"], rows[4]["width"]) == (6, 96), rows[4]["orientation"]
    assert rows[3] == {"image": str(images / "d_broken.png"), "error": rows[3]["error"]}
    assert "truncated" in rows[3]["error"] or "cannot decode" in rows[3]["error"], rows[3]
    assert f"{images / 'd_broken.png'}: " in run.stderr

    cli, cli_run = cli_rows(str(images), "--backend", backend)
    assert cli_run.returncode == 1, cli_run.stderr
    assert "d_broken.png" in cli_run.stderr
    assert_rows_equal_cli(rows, cli)
    assert all(r["parameters"]["canny_thresholds"] == "adaptive" for r in cli)

    # One detector per worker, built once, whatever number of images it ran.
    statuses = worker_statuses(cluster)
    assert len(statuses) == 2
    for s in statuses:
        assert (s["builds"], s["error"], s["backend"]) == (1, None, backend), s
    assert sum(s["images"] for s in statuses) == 4


def test_list_file_knobs_and_missing_file(cluster, images, tmp_path):
    listed = [
        str(images / "c_colour.ppm"),
        str(tmp_path / "missing.png"),
        str(images / "a_blocks.png"),
    ]
    list_file = tmp_path / "paths.txt"
    list_file.write_text("\n".join(listed[:2]) + "\n\n" + listed[2] + "\n")
    out = tmp_path / "rows.jsonl"
    flags = ["--max-corners", "3", "--half-size", "3"]
    run = run_script(
        cluster, str(list_file), "--backend", "reference", *flags, "--canny-low", "3",
        "--out", str(out), "-q",
    )  # fmt: skip
    assert run.returncode == 1, run.stderr
    rows = read_rows(out)
    assert [r["image"] for r in rows] == listed
    assert rows[1]["error"].startswith("cannot read:"), rows[1]
    assert set(rows[1]) == {"image", "error"}

    cli, _ = cli_rows(listed[0], listed[2], "--backend", "reference", *flags, "--canny-low", "3")
    assert [len(r["corners"]) for r in cli] == [3, 3]
    assert [rows[0], rows[2]] == cli  # every field exactly
    assert cli[0]["parameters"]["canny_thresholds"] == "absolute"


def test_usage_errors(cluster, images, tmp_path):
    run = run_script(cluster, str(images), "--half-size=-1")
    assert run.returncode == 2 and "half_size" in run.stderr, run.stderr
    empty = tmp_path / "empty"
    empty.mkdir()
    run = run_script(cluster, str(empty))
    assert run.returncode == 2 and "no image files" in run.stderr, run.stderr
