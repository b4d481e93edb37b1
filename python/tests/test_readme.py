"""README.md's Python examples run as written, and what their comments say
they give is what they give."""

from __future__ import annotations

import ast
import json
import os
import re
import shlex

import numpy as np

from conftest import REPO, run_cli
from test_cli_parity import assert_same_corners


def python_blocks() -> list:
    text = (REPO / "README.md").read_text(encoding="utf-8")
    return re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)


def test_the_python_example_runs_and_gives_what_it_says(gpu):
    blocks = python_blocks()
    assert blocks, "README.md has no ```python block"
    example = blocks[0]
    # Every line runs; the ones commented with a literal tuple must equal it.
    namespace: dict = {}
    cwd = os.getcwd()
    os.chdir(REPO)
    try:
        checked = 0
        for line in example.splitlines():
            code, _, comment = line.partition("#")
            code = code.strip()
            if not code:
                continue
            try:
                promised = ast.literal_eval(comment.strip())
            except (ValueError, SyntaxError):
                exec(code, namespace)
                continue
            value = eval(code, namespace)
            assert value == promised, (code, value)
            checked += 1
    finally:
        os.chdir(cwd)
    assert checked >= 1
    # What the comments promise in words.
    det, photo = namespace["det"], namespace["photo"]
    corners = det.detect(photo)
    assert len(corners) > 0
    # The command its comment names gives the same corners.
    (line,) = [x for x in example.splitlines() if x.startswith("det.detect(photo)")]
    (command,) = re.findall(r"`optcorner (detect [^`]+)`", line)
    out = run_cli(*shlex.split(command), "--backend", det.backend, "--format", "json")
    assert out.returncode == 0, out.stderr
    assert_same_corners(corners, json.loads(out.stdout)["corners"])
    assert namespace["optcorner"].to_cv(corners).shape == (len(corners), 1, 2)
    assert np.all(np.diff(corners["response"]) <= 0), "strongest first"


def test_every_python_block_parses():
    for block in python_blocks():
        ast.parse(block)
