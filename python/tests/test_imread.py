"""`optcorner.imread` / `imdecode`: the CLI's decoder from Python (its
parity with the CLI's corners is in test_cli_parity.py), and its errors in
Python's terms: OSError for a file that cannot be read, ValueError naming
the file and the reason for one that is not an image it reads."""

from __future__ import annotations

import errno

import numpy as np
import pytest

import optcorner
from conftest import REPO, scene, write_pnm

SAMPLE = REPO / "examples" / "data" / "blocks.png"


def test_imread_returns_the_files_pixels(tmp_path):
    grey16 = (scene().astype(np.uint16) * 251 + 17).astype(np.uint16)
    write_pnm(tmp_path / "a.pgm", grey16)
    got = optcorner.imread(tmp_path / "a.pgm")
    assert got.dtype == np.uint16 and got.shape == grey16.shape
    assert np.array_equal(got, grey16)
    grey8 = scene()
    write_pnm(tmp_path / "b.pgm", grey8)
    assert np.array_equal(optcorner.imread(str(tmp_path / "b.pgm")), grey8)
    assert np.array_equal(optcorner.imread(bytes(tmp_path / "b.pgm")), grey8)
    pixels, orientation = optcorner.imread(SAMPLE, return_orientation=True)
    assert pixels.dtype == np.uint8 and orientation == 1


def test_missing_file_is_file_not_found(tmp_path):
    missing = tmp_path / "missing.png"
    with pytest.raises(FileNotFoundError) as info:
        optcorner.imread(missing)
    assert info.value.errno == errno.ENOENT
    assert info.value.filename == str(missing)
    assert "missing.png" in str(info.value)


def test_folder_is_a_directory_error(tmp_path):
    with pytest.raises(IsADirectoryError) as info:
        optcorner.imread(tmp_path)
    assert info.value.filename == str(tmp_path)


@pytest.mark.parametrize(
    "name, data, reason",
    [
        ("empty.png", b"", "cannot decode: the file is empty"),
        ("notes.dat", b"not an image at all\n", "cannot decode: not a recognised image format"),
        ("notes.png", b"not an image at all\n", "cannot decode: Format error decoding Png"),
        ("anim.gif", b"GIF89a\x01\x00\x01\x00\x00\x00\x00;", "unsupported format: GIF"),
        ("cut.png", SAMPLE.read_bytes()[:600], "cannot decode"),
    ],
)
def test_bad_files_are_value_errors_naming_file_and_reason(tmp_path, name, data, reason):
    path = tmp_path / name
    path.write_bytes(data)
    with pytest.raises(ValueError) as info:
        optcorner.imread(path)
    message = str(info.value)
    assert message.startswith(f"{path}: "), message
    assert reason in message, message
    # Bytes have no name, so no extension to fall back on for the format.
    if data and name != "notes.png":
        with pytest.raises(ValueError, match=reason):
            optcorner.imdecode(data)


def test_max_pixels_refuses_from_the_header(tmp_path):
    with pytest.raises(ValueError) as info:
        optcorner.imread(SAMPLE, max_pixels=1000)
    assert str(info.value) == f"{SAMPLE}: too large: 320×240 is more than max_pixels=1000 pixels"
    assert optcorner.imread(SAMPLE, max_pixels=320 * 240).shape == (240, 320)
    with pytest.raises(ValueError, match="max_pixels must be at least 1, got 0"):
        optcorner.imread(SAMPLE, max_pixels=0)
    with pytest.raises(TypeError, match="max_pixels must be an int, got float"):
        optcorner.imread(SAMPLE, max_pixels=1e6)


def test_wrong_argument_types_say_what_is_taken():
    with pytest.raises(TypeError, match="path must be a str or os.PathLike, got int"):
        optcorner.imread(3)
    with pytest.raises(TypeError, match="data must be bytes, got str"):
        optcorner.imdecode("blocks.png")
