"""Shared CLI output helpers."""

import json

import numpy as np

from aohm.cli.output import print_json, ranges, xyz


def test_json_has_no_nan(capsys):
    print_json({"a": float("nan"), "b": [1.0, float("inf")], "c": np.array([np.nan, 2.0]), "d": np.float64("nan")})
    assert json.loads(capsys.readouterr().out) == {"a": None, "b": [1.0, None], "c": [None, 2.0], "d": None}


def test_ranges_and_xyz():
    assert ranges([1, 2, 3, 7, 9, 10]) == "1-3, 7, 9-10"
    assert ranges([]) == "none"
    assert xyz([1, 2.5, -3]) == "(1.0000, 2.5000, -3.0000)"
    assert xyz(np.zeros(3), "8.3f") == "(   0.000,    0.000,    0.000)"
