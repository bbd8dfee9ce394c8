"""The write-or-check step shared by the oracle scripts.

Each script computes a reference file with an outside tool (SymPy, pint) and either writes it
or, with --check, compares it with the committed copy and exits 1 with a diff when they differ
(CI runs the --check form, so the committed files cannot drift from the tools).

A JSON file of floating-point results from NumPy and SciPy may be checked to a relative
tolerance instead of byte for byte: their vectorised kernels round the last digit differently
from one CPU to another (AVX2 or AVX-512), so the same versions regenerate the same document
with a few numbers one unit in the last place apart. Structure, strings and the numbers'
count must still match exactly.
"""

import argparse
import difflib
import json
import pathlib
import sys


def worst_difference(old, new):
    """The largest difference between two parsed JSON documents' numbers, each relative to the
    largest magnitude in its list (or to itself outside a list); None when they differ in
    anything but numbers' values (keys, lengths, strings, types)."""
    def number(v):
        return isinstance(v, (int, float)) and not isinstance(v, bool)

    def relative(a, b, scale):
        if a == b:
            return 0.0
        size = max(abs(a), abs(b), scale)
        difference = abs(a - b)
        # A NaN or an infinity on one side only never agrees.
        if not (size > 0 and difference == difference and difference != float("inf")):
            return float("inf")
        return difference / size

    if number(old):
        return relative(old, new, 0.0) if number(new) else None
    if isinstance(old, dict):
        if not isinstance(new, dict) or old.keys() != new.keys():
            return None
        parts = [worst_difference(old[k], new[k]) for k in old]
    elif isinstance(old, list):
        if not isinstance(new, list) or len(old) != len(new):
            return None
        scale = max((abs(v) for v in old if number(v)), default=0.0)
        parts = [relative(a, b, scale) if number(a) and number(b) else worst_difference(a, b)
                 for a, b in zip(old, new)]
    else:
        return 0.0 if type(old) is type(new) and old == new else None
    return None if None in parts else max(parts, default=0.0)


def run(description: str, path: pathlib.Path, generate, summary: str, tool: str,
        tolerance: float | None = None) -> int:
    """Parses --check, then writes `generate()` to `path` or checks it against `path`: byte
    for byte, or with `tolerance` (a JSON file) its numbers to that relative difference."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--check", action="store_true",
                        help="compare with the committed file; exit 1 with a diff if it differs")
    args = parser.parse_args()
    text = generate()
    if args.check:
        old = path.read_text(encoding="utf-8") if path.exists() else ""
        if old != text and tolerance is not None and old:
            worst = worst_difference(json.loads(old), json.loads(text))
            if worst is not None and worst <= tolerance:
                print(f"{path.name}: {summary} agree with {tool} to {worst:.1e} relative"
                      f" (tolerance {tolerance:.0e}; the last digits differ on this CPU)")
                return 0
        if old != text:
            sys.stdout.writelines(difflib.unified_diff(old.splitlines(True), text.splitlines(True),
                                                       f"{path} (committed)", f"{path} (regenerated)", n=0))
            print(f"{path} is out of date with {tool}; rerun without --check", file=sys.stderr)
            return 1
        print(f"{path.name}: {summary} agree with {tool}")
        return 0
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    print(f"wrote {path} ({summary})")
    return 0
