"""Motions: the bundled ones (``bundled()``) and ``load(name_or_path)``.

A :class:`Motion` is what a study is told about the motion (name or file, side, filtering,
timing); ``load`` also loads it once, so that a bad file raises :class:`exoforge.InputError`
here, and reports the stride the study evaluates (exactly one: docs/study.md).
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np

from . import _native

PathLike = Union[str, "os.PathLike[str]"]


@dataclass(frozen=True)
class Motion:
    """A motion as a study uses it.

    Attributes:
        name_or_path: a bundled motion's name (``bundled()``) or a motion file (.csv, OpenSim
            .mot/.sto, C3D, IMU CSV).
        side: ``"right"`` or ``"left"``: which leg.
        cycle_duration_s: duration (s) of cycle-normalised data.
        cutoff_hz: low-pass cutoff (Hz) of the derivatives; 0 = finite differences.
        grf: OpenSim ground-reaction .mot for an OpenSim coordinates file.
        external_loads: OpenSim ExternalLoads XML for ``grf``.
        time_scale: play slower (> 1) or faster (< 1): durations × R.
        walking_speed_mps: (from, to) in m/s: rescale the cadence (0.4–1.6 m/s).
        heel_strike_pct, toe_off_pct: events (% of the cycle) for a motion without events.
        name: the loaded motion's name; stride: the stride evaluated (dict: start, duration,
            rule); stride_time_s: its sample times (s); notes: how it was loaded.
    """

    name_or_path: str = "winter-walking"
    side: str = "right"
    cycle_duration_s: Optional[float] = None
    cutoff_hz: float = 6.0
    grf: Optional[str] = None
    external_loads: Optional[str] = None
    time_scale: Optional[float] = None
    walking_speed_mps: Optional[Tuple[float, float]] = None
    heel_strike_pct: Optional[float] = None
    toe_off_pct: Optional[float] = None
    name: str = field(default="", compare=False)
    stride: Dict[str, Any] = field(default_factory=dict, compare=False, repr=False)
    stride_time_s: np.ndarray = field(default_factory=lambda: np.zeros(0), compare=False, repr=False)
    notes: List[str] = field(default_factory=list, compare=False, repr=False)

    def study_kwargs(self) -> Dict[str, Any]:
        """The keyword arguments of :class:`exoforge._native.StudyArgs` for this motion."""
        return {
            "motion": self.name_or_path,
            "side": self.side,
            "cycle_duration_s": self.cycle_duration_s,
            "cutoff_hz": self.cutoff_hz,
            "grf": self.grf,
            "external_loads": self.external_loads,
            "time_scale": self.time_scale,
            "walking_speed_mps": self.walking_speed_mps,
            "heel_strike_pct": self.heel_strike_pct,
            "toe_off_pct": self.toe_off_pct,
        }


#: The fields that describe the motion (the rest is what loading found).
_SPEC_FIELDS = (
    "name_or_path",
    "side",
    "cycle_duration_s",
    "cutoff_hz",
    "grf",
    "external_loads",
    "time_scale",
    "walking_speed_mps",
    "heel_strike_pct",
    "toe_off_pct",
)


def _path(p: Optional[PathLike]) -> Optional[str]:
    return None if p is None else os.fspath(p)


def load(
    name_or_path: PathLike = "winter-walking",
    *,
    side: str = "right",
    cycle_duration_s: Optional[float] = None,
    cutoff_hz: float = 6.0,
    grf: Optional[PathLike] = None,
    external_loads: Optional[PathLike] = None,
    time_scale: Optional[float] = None,
    walking_speed_mps: Optional[Tuple[float, float]] = None,
    heel_strike_pct: Optional[float] = None,
    toe_off_pct: Optional[float] = None,
) -> Motion:
    """Loads a motion (bundled name or file) once and chooses its stride.

    Raises :class:`exoforge.InputError` with the CLI's message for a bad file or value.
    """
    spec = Motion(
        name_or_path=os.fspath(name_or_path),
        side=side,
        cycle_duration_s=cycle_duration_s,
        cutoff_hz=cutoff_hz,
        grf=_path(grf),
        external_loads=_path(external_loads),
        time_scale=time_scale,
        walking_speed_mps=None if walking_speed_mps is None else tuple(walking_speed_mps),
        heel_strike_pct=heel_strike_pct,
        toe_off_pct=toe_off_pct,
    )
    info = json.loads(_native.motion_load(_native.StudyArgs(**spec.study_kwargs())))
    return Motion(
        **{k: getattr(spec, k) for k in _SPEC_FIELDS},
        name=info["name"],
        stride=info["stride"],
        stride_time_s=np.asarray(info["stride_time_s"], dtype=np.float64),
        notes=info["notes"],
    )


def bundled() -> List[Dict[str, Any]]:
    """The bundled motions: name, subject_mass_kg, description, source (``exoforge motion list``)."""
    return json.loads(_native.motion_list())


def as_motion(motion: Union[Motion, PathLike, None]) -> Motion:
    """A :class:`Motion` from a Motion, a bundled name or a path (``None``: Winter's trial)."""
    if motion is None:
        return Motion()
    if isinstance(motion, Motion):
        return motion
    return Motion(name_or_path=os.fspath(motion))
