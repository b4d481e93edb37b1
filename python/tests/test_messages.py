"""Errors and help in Python's words, not Rust's or the CLI's: each test
fails on the message the binding gave before (the no-adapter message:
test_behaviour.py)."""

from __future__ import annotations

import numpy as np
import pytest

import optcorner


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
