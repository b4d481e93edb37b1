"""`list_images` lists a folder as `optcorner detect FOLDER` does, and says
which folder it cannot list."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

import optcorner
from conftest import REPO, run_cli


@pytest.fixture()
def tree(tmp_path: Path) -> Path:
    """Images in a folder and a subfolder, besides files a listing skips:
    the CLI's overlay, a text file, a numpy file, a symlinked folder."""
    blocks = (REPO / "examples" / "data" / "blocks.png").read_bytes()
    (tmp_path / "sub" / "deeper").mkdir(parents=True)
    for name in ["b.png", "A.PNG", "sub/c.png", "sub/deeper/d.png", "x.overlay.png"]:
        (tmp_path / name).write_bytes(blocks)
    (tmp_path / "notes.txt").write_text("not an image\n")
    (tmp_path / "array.npy").write_bytes(b"")
    os.symlink(tmp_path / "sub", tmp_path / "link")
    return tmp_path


def cli_listing(*args: str) -> list:
    # The reference backend: the listing, not the detection, is under test.
    out = run_cli(
        "detect", *args, "--backend", "reference", "--format", "jsonl", "-q", "--max-corners", "1"
    )
    assert out.returncode == 0, out.stderr
    return [json.loads(line)["image"] for line in out.stdout.splitlines()]


@pytest.mark.parametrize("recursive", [False, True])
def test_the_cli_s_order_and_choice(tree, recursive):
    flags = ["-r"] if recursive else []
    want = cli_listing(str(tree), *flags)
    got = optcorner.list_images(tree, recursive=recursive)
    assert got == want
    names = [os.path.relpath(p, tree) for p in got]
    if recursive:
        assert names == ["A.PNG", "b.png", "sub/c.png", "sub/deeper/d.png"]
    else:
        assert names == ["A.PNG", "b.png"]


def test_more_extensions_and_names(tree):
    got = optcorner.list_images(str(tree), also=("npy",))
    assert [os.path.basename(p) for p in got] == ["A.PNG", "array.npy", "b.png"]
    assert optcorner.is_image_name("photo.JPG")
    assert not optcorner.is_image_name("photo.overlay.png")
    assert not optcorner.is_image_name("a.npy")
    assert optcorner.is_image_name("a.npy", also=[".NPY"])
    with pytest.raises(TypeError, match="also must be extensions"):
        optcorner.list_images(tree, also="npy")
    with pytest.raises(TypeError, match="also must be extensions"):
        optcorner.is_image_name("a.npy", also=b"npy")
    with pytest.raises(TypeError, match=r"each extension must be a str, got 3"):
        optcorner.list_images(tree, also=[3])


def test_bytes_paths_and_undecodable_names(tree):
    # A bytes folder lists as its str; a name that is not UTF-8 is listed
    # (as os.fsdecode gives it) and judged by its extension.
    assert optcorner.list_images(os.fsencode(tree)) == optcorner.list_images(tree)
    odd = os.fsdecode(b"\xff.png")
    (tree / odd).write_bytes(b"")
    assert str(tree / odd) in optcorner.list_images(tree)
    assert optcorner.is_image_name(odd) and optcorner.is_image_name(b"\xff.png")
    with pytest.raises(TypeError, match="folder must be a str or os.PathLike, got int"):
        optcorner.list_images(3)


def test_a_folder_that_cannot_be_listed_is_named(tree):
    with pytest.raises(FileNotFoundError) as missing:
        optcorner.list_images(tree / "nope")
    assert missing.value.filename == str(tree / "nope")
    with pytest.raises(NotADirectoryError) as file:
        optcorner.list_images(tree / "b.png")
    assert file.value.filename == str(tree / "b.png")
