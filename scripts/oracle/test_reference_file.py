#!/usr/bin/env python3
"""Checks reference_file's numeric comparison of JSON documents (run by CI, no dependencies):
numbers one unit in the last place apart agree, anything else that differs does not."""

import math

import reference_file

worst = reference_file.worst_difference


def main():
    # The last digit of a Lomb-Scargle power as NumPy rounds it with AVX2 and with AVX-512.
    assert worst([0.1361001833782217, 4.4], [0.13610018337822155, 4.4]) < 1e-16
    assert worst({"a": [1.0, 2.0]}, {"a": [1.0, 2.0]}) == 0.0
    # Relative to the list's largest magnitude: a cancelled zero against a residue.
    assert worst([0.0, 1.0], [1e-17, 1.0]) == 1e-17
    # A real change is a large difference; a lone number is relative to itself.
    assert worst([0.31524941068043894, 1.0], [0.31524941, 1.0]) > 1e-12
    assert worst(0.0, 1e-300) == 1.0
    # A NaN or an infinity on one side never agrees, wherever it is in the list.
    for bad in [float("nan"), float("inf")]:
        assert math.isinf(worst([0.0, 1.0], [bad, 1.0]))
        assert math.isinf(worst([1.0, 0.0], [1.0, bad]))
    # Anything but a number's value: no agreement at all.
    for old, new in [({"a": [1, 2]}, {"a": [1, 2, 3]}), ({"a": 1}, {"b": 1}),
                     ({"v": "2.4.6"}, {"v": "2.4.7"}), ([1.0], ["1.0"]), ([True], [1])]:
        assert worst(old, new) is None, (old, new)
    print("reference_file: numeric comparison checked")


if __name__ == "__main__":
    main()
