"""Errors and help in Python's words, not Rust's or the CLI's: each test
fails on the message the binding gave before (issue 30, point 6)."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

import optcorner

NO_ADAPTER = """
import optcorner
try:
    optcorner.Detector("gpu")
except optcorner.NoAdapterError as e:
    print("NO ADAPTER:", e)
else:
    print("ADAPTER FOUND")
"""


def test_no_adapter_message_names_the_python_backend_and_only_this_hosts_apis():
    env = dict(os.environ)
    env["VK_ICD_FILENAMES"] = "/nonexistent/no_driver.json"
    env["VK_DRIVER_FILES"] = "/nonexistent/no_driver.json"
    out = subprocess.run(
        [sys.executable, "-c", NO_ADAPTER], env=env, capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 0, out.stderr
    if "ADAPTER FOUND" in out.stdout:
        pytest.skip("an adapter is found even without a Vulkan driver (another API)")
    message = out.stdout.split("NO ADAPTER:", 1)[1].strip()
    assert message.endswith('backend="reference" needs no GPU'), message
    assert "Backend::Reference" not in message and "--backend" not in message, message
    assert "not compiled in" not in message, message
    if sys.platform.startswith("linux"):
        assert "vulkan" in message and "mesa-vulkan-drivers" in message, message
        assert "metal" not in message and "dx12" not in message, message


@pytest.mark.parametrize(
    "value, shown",
    [(None, "got None"), ([None, None], "got list of dtype object"), ("x.png", "got str 'x.png'")],
)
def test_detect_of_a_non_image_says_what_was_passed_and_what_is_taken(reference, value, shown):
    with pytest.raises(TypeError) as info:
        reference.detect(value)
    message = str(info.value)
    assert shown in message, message
    assert "uint8, uint16 or float32" in message and "(H, W)" in message, message
    assert "(object)" not in message, message
    if isinstance(value, str):
        assert "optcorner.imread(path)" in message, message


def test_help_writes_bools_and_none_as_python_does():
    doc = optcorner.__doc__
    assert "(True or False) [default True; paper preset False]" in doc, doc
    assert "true or false" not in doc and "[default true" not in doc
    assert "None (none" not in doc
    # What None means, once: the adaptive rule's knobs unset are absolute.
    assert "a number ≥ 0, or None (absolute)) [default 5; paper preset None (absolute)]" in doc
    assert "a whole number ≥ 1, or None (all), corners) [default None (all)]" in doc
    # Choices are strings.
    assert 'one of "paper", "symmetric")' in doc, doc


def test_unknown_knob_in_a_config_names_it_and_the_knobs():
    config = {"bogus": 1}
    with pytest.raises(TypeError) as info:
        optcorner.Detector("reference", **config)
    message = str(info.value)
    assert message.startswith("unknown knob 'bogus'; the knobs are half_size, "), message
    assert "invalid bogus" not in message and "no such knob" not in message
    with pytest.raises(ValueError, match="unknown knob 'bogus'"):
        optcorner.parse_knob("bogus", "1")


def test_wrong_array_dtype_still_names_the_dtype(reference):
    with pytest.raises(TypeError, match="got a numpy array of dtype complex128 \\(complex\\)"):
        reference.detect(np.zeros((8, 8), np.complex128))
