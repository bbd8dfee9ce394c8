"""Accelerometer recordings: sample rate and jitter, spectrum, dominant peaks, the sine fit
of the fundamental and its harmonics, and the displacement amplitude A/(2πf)², as
`sulky signal` reports them."""

from __future__ import annotations

import json
import os
from typing import Any, Optional, Sequence, Tuple, Union

from . import _sulky

__all__ = ["analyse"]


def analyse(
    path: Union[str, "os.PathLike[str]"],
    column: Union[None, str, Sequence[str]] = None,
    *,
    time: Optional[str] = None,
    sheet: Optional[str] = None,
    scale: str = "m/s^2",
    band: Optional[Tuple[float, float]] = None,
    harmonics: int = 2,
    window: str = "hann",
) -> dict[str, Any]:
    """Analyses the recording at `path` (CSV with a header, or an .xlsx sheet).

    column: the column(s) to analyse, by name or 0-based index as text (all named columns but
        the time when None). time: the time column (seconds). scale: the recorded unit,
        `g`, `m/s^2`, `ft/s^2` or a factor to m/s². band: (low, high) in Hz where the
        fundamental is sought. harmonics: how many harmonics the sine fit adds. window:
        `hann` or `rectangular`.

    Returns the report of `sulky signal --format json` as a dict: samples, duration_s,
    sample_rate_hz, uniform, method, and per column its offset, rms, fundamental
    (freq_hz, amplitude, phase_rad with standard errors), harmonics, peaks and
    displacement_amplitude_m. Raises SignalError when the file cannot be read (the row and
    column at fault) or nothing can be fitted, ValueError for a bad setting.
    """
    if column is None:
        columns: list[str] = []
    elif isinstance(column, str):
        columns = [column]
    else:
        columns = [str(c) for c in column]
    text = _sulky.analyse_json(
        os.fspath(path),
        columns,
        time,
        sheet,
        str(scale),
        None if band is None else (float(band[0]), float(band[1])),
        int(harmonics),
        window,
    )
    return json.loads(text)
