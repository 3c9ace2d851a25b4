"""Control simulation of an actuated exoskeleton (``exoforge control simulate``).

``simulate(config)`` runs a control scenario's cycloid experiments (a TOML file, every unit in
its key names; data/examples/control_*.toml, equations in docs/control.md) and returns the
Table V metrics of Otten et al. (2015) per experiment and joint, the gravity check, and every
recorded sample of every channel.
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Optional, Union

from . import _native
from ._table import Table

PathLike = Union[str, "os.PathLike[str]"]


class Experiment:
    """One experiment's run.

    Attributes:
        name: the experiment (``"slow"``, ``"fast"``, …).
        outcome: the run's end (safety stop or not), metrics: per joint, tracking error (rad),
            overshoot (%), static error (rad), settling time (s), coupling error (rad); moves:
            per move.
        rms_joint_torque_Nm: RMS of the torque on each joint (N·m).
        series: every recorded sample: ``time_s`` and ``<joint>_<channel>`` (``q_rad``,
            ``ref_rad``, ``qd_rad_per_s``, ``tau_ref_Nm``, ``tau_meas_Nm``, ``tau_joint_Nm``,
            ``command_V`` or ``command_Nm``).
    """

    def __init__(self, d: Dict[str, Any]):
        self._d = d
        self.name: str = d["name"]
        self.outcome: Dict[str, Any] = d["outcome"]
        self.metrics: List[Dict[str, Any]] = d["metrics"]
        self.moves: List[Dict[str, Any]] = d["moves"]
        self.rms_joint_torque_Nm: List[float] = d["rms_joint_torque_Nm"]
        self.series = Table({k: _array(v) for k, v in d["series"].items()})

    def to_pandas(self):
        """The time series as a :class:`pandas.DataFrame` (needs pandas)."""
        return self.series.to_pandas()

    def __repr__(self) -> str:
        return f"Experiment({self.name!r}, {self.series.rows} samples)"


def _array(values: List[float]):
    import numpy as np

    return np.asarray(values, dtype=np.float64)


class SimulationResult:
    """A scenario's experiments (``exoforge control simulate``).

    Attributes:
        name, joints, control_rate_Hz: the scenario; notes: the CLI's (the scenario's, each
            experiment's outcome and metrics, gravity check, weight support).
        experiments: one :class:`Experiment` per experiment run.
        metadata: the CLI's JSON metadata (experiments, gravity_check, weight_support,
            integration).
    """

    def __init__(self, d: Dict[str, Any]):
        self._d = d
        self.name: str = d["name"]
        self.joints: List[str] = d["joints"]
        self.control_rate_Hz: float = d["control_rate_Hz"]
        self.notes: List[str] = d["notes"]
        self.experiments = [Experiment(e) for e in d["experiments"]]
        self.metadata: Dict[str, Any] = d["metadata"]

    def experiment(self, name: str) -> Experiment:
        """The experiment called ``name``."""
        for e in self.experiments:
            if e.name == name:
                return e
        raise KeyError(name)

    def to_dict(self) -> Dict[str, Any]:
        """Everything as a dict (the JSON the package parsed)."""
        return self._d

    def __repr__(self) -> str:
        return f"SimulationResult({self.name!r}, experiments {[e.name for e in self.experiments]})"


def simulate(
    config: Optional[PathLike] = None, *, experiment: Optional[str] = None, force: bool = False
) -> SimulationResult:
    """Runs the scenario's experiments (or only ``experiment``).

    Args:
        config: control scenario TOML; default: the bundled LIMPACT example
            (data/examples/control_limpact_upper_limb.toml), as ``exoforge control simulate``.
        experiment: run only this one.
        force: simulate virtual stiffnesses at or above the spring stiffness (not passive).
    """
    return SimulationResult(
        json.loads(
            _native.control_simulate(
                None if config is None else os.fspath(config),
                experiment=experiment,
                force=force,
            )
        )
    )
