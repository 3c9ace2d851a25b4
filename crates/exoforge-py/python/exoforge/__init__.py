"""Exoforge from Python: joint torques, drivetrain design, hydraulics, populations and control
of wearable exoskeletons.

Every function makes the same library call as the ``exoforge`` command (the ``exoforge-study``
crate), so the same inputs give the same numbers to the last bit. SI units inside; every
name carries its unit (``hip_torque_Nm``, ``stature_m``). Bad input raises
:class:`InputError` (a :class:`ValueError`) with the message the CLI prints.

    import exoforge
    person = exoforge.Person(sex="male", stature_m=1.80, mass_kg=80.0)
    t = exoforge.torques(person=person, motion=exoforge.motion.load("winter-walking"))
    print(t.peak_abs_torque_Nm)           # {'hip': …, 'knee': …, 'ankle': …} N·m
    df = t.to_pandas()                    # columns time_s, hip_torque_Nm, …
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native, control, motion
from ._native import InputError, InternalError
from ._table import Table, array
from .motion import Motion, as_motion

__all__ = [
    "Catalog",
    "Check",
    "DesignJoint",
    "DesignResult",
    "HydraulicResult",
    "InputError",
    "InternalError",
    "Motion",
    "Person",
    "PopulationResult",
    "Table",
    "TorqueResult",
    "control",
    "design",
    "hydraulic",
    "motion",
    "population",
    "population_merge",
    "torques",
]

__version__: str = _native.__version__

PathLike = Union[str, "os.PathLike[str]"]
JOINTS = ("hip", "knee", "ankle")


def _path(p: Optional[PathLike]) -> Optional[str]:
    return None if p is None else os.fspath(p)


@dataclass(frozen=True)
class Person:
    """A person: sex, stature (m) and body mass (kg), and how their segments are estimated.

    Attributes:
        sex: ``"male"`` or ``"female"``.
        stature_m: stature (m), 0 < H ≤ 2.5.
        mass_kg: body mass (kg), 0 < m ≤ 400.
        bsp: body-segment parameter table, ``"de-leva"`` (de Leva 1996) or ``"dempster"``.
        bsp_table: a CSV table of your own (replaces ``bsp``).
        lengths_m: measured segment lengths (m) replacing the stature rule, e.g.
            ``{"thigh": 0.44}``.
        trunk: ``"single"`` or ``"three-part"``.

    A field left ``None`` is the motion's trial subject's where the source gives it (and
    ``Person()`` with nothing given is the trial's own subject); docs/study.md.
    """

    sex: Optional[str] = None
    stature_m: Optional[float] = None
    mass_kg: Optional[float] = None
    bsp: str = "de-leva"
    bsp_table: Optional[str] = None
    lengths_m: Mapping[str, float] = field(default_factory=dict)
    trunk: str = "single"

    def study_kwargs(self) -> Dict[str, Any]:
        """The keyword arguments of :class:`exoforge._native.StudyArgs` for this person."""
        return {
            "sex": self.sex,
            "stature_m": self.stature_m,
            "mass_kg": self.mass_kg,
            "bsp": self.bsp,
            "bsp_table": _path(self.bsp_table),
            "lengths_m": [(k, float(v)) for k, v in dict(self.lengths_m).items()],
            "trunk": self.trunk,
        }


def _study(
    person: Optional[Person],
    motion_: Union[Motion, PathLike, None],
    exoskeleton: Optional[PathLike],
    mode: str = "dynamic",
    method: str = "exoforge",
) -> "_native.StudyArgs":
    kw: Dict[str, Any] = {}
    kw.update((person or Person()).study_kwargs())
    kw.update(as_motion(motion_).study_kwargs())
    return _native.StudyArgs(
        **kw, exoskeleton=_path(exoskeleton), mode=mode, method=method
    )


def _vectors(values: Optional[List[List[float]]]) -> Optional[np.ndarray]:
    """Per-sample hip/knee/ankle triples as an (n, 3) array."""
    if values is None:
        return None
    return np.array(values, dtype=np.float64).reshape(-1, 3)


class TorqueResult:
    """Joint torques and powers over the stride (``exoforge torques``).

    Arrays have one row per stride sample; (n, 3) arrays have columns hip, knee, ankle.

    Attributes:
        time_s, gait_cycle_pct: sample times (s) and position in the cycle (%).
        phase: ``"stance"`` / ``"swing"`` per sample. support_share: share of the upper body
            carried (support/swing model; NaN where not used).
        angle_rad, velocity_radps: joint angles (rad) and velocities (rad/s), + = flexion /
            dorsiflexion.
        torque_Nm: joint torque (N·m), the generalised force conjugate to the angle.
        power_W: torque × angular velocity (W); ``None`` for the paper's static equations.
        limb_torque_Nm, structure_torque_Nm, drive_torque_Nm: the split with an exoskeleton
            worn (``None`` without one).
        published_Nm: the source's published moments × body mass, when it has them.
        joints: per joint: peak |τ|, RMS τ, peak |power|, split peaks, reflected inertia.
        notes: conventions, sources and assumptions.
    """

    def __init__(self, d: Dict[str, Any]):
        self._d = d
        self.time_s = np.asarray(d["time_s"], dtype=np.float64)
        self.gait_cycle_pct = np.asarray(d["gait_cycle_pct"], dtype=np.float64)
        self.phase = np.asarray(d["phase"], dtype=object)
        self.support_share = array(d["support_share"]).astype(np.float64)
        self.angle_rad = _vectors(d["angle_rad"])
        self.velocity_radps = _vectors(d["velocity_radps"])
        self.torque_Nm = _vectors(d["torque_nm"])
        self.power_W = _vectors(d["power_w"])
        split = d.get("split")
        self.limb_torque_Nm = _vectors(split["limb_nm"]) if split else None
        self.structure_torque_Nm = _vectors(split["structure_nm"]) if split else None
        self.drive_torque_Nm = _vectors(split["drive_nm"]) if split else None
        self.published_Nm = _vectors(d.get("published_nm"))
        self.joints: List[Dict[str, Any]] = d["joints"]
        self.notes: List[str] = d["notes"]
        self.stride: Dict[str, Any] = d["stride"]
        self.masses: Dict[str, float] = d["masses"]
        self.motion: str = d["motion"]
        self.person: str = d["person"]

    @property
    def peak_abs_torque_Nm(self) -> Dict[str, float]:
        """Peak |torque| per joint (N·m)."""
        return {j["joint"]: j["peak_abs_torque_nm"] for j in self.joints}

    def to_dict(self) -> Dict[str, Any]:
        """The study's ``TorqueResult`` as a dict (its JSON serialisation)."""
        return self._d

    def table(self) -> Table:
        """The CLI's table: one row per sample, its columns (``hip_torque_Nm``, …)."""
        deg = np.degrees(self.angle_rad)
        cols: Dict[str, np.ndarray] = {
            "time_s": self.time_s,
            "gait_cycle_pct": self.gait_cycle_pct,
            "phase": self.phase,
            "support_share": self.support_share,
            "hip_flexion_deg": deg[:, 0],
            "knee_flexion_deg": deg[:, 1],
            "ankle_dorsiflexion_deg": deg[:, 2],
        }
        n = len(self.time_s)
        power = self.power_W if self.power_W is not None else np.full((n, 3), np.nan)
        for k, j in enumerate(JOINTS):
            cols[f"{j}_torque_Nm"] = self.torque_Nm[:, k]
        for k, j in enumerate(JOINTS):
            cols[f"{j}_power_W"] = power[:, k]
        if self.limb_torque_Nm is not None:
            for part, v in (
                ("limb", self.limb_torque_Nm),
                ("structure", self.structure_torque_Nm),
                ("drive", self.drive_torque_Nm),
            ):
                for k, j in enumerate(JOINTS):
                    cols[f"{j}_{part}_torque_Nm"] = v[:, k]
        if self.published_Nm is not None:
            for k, j in enumerate(JOINTS):
                cols[f"{j}_published_Nm"] = self.published_Nm[:, k]
        return Table(cols)

    def to_pandas(self):
        """The table as a :class:`pandas.DataFrame` (needs pandas)."""
        return self.table().to_pandas()

    as_dataframe = to_pandas

    def __repr__(self) -> str:
        p = self.peak_abs_torque_Nm
        return (
            f"TorqueResult({self.motion}, {len(self.time_s)} samples, peak |τ| hip "
            f"{p['hip']:.1f} / knee {p['knee']:.1f} / ankle {p['ankle']:.1f} N·m)"
        )


def torques(
    person: Optional[Person] = None,
    motion: Union[Motion, PathLike, None] = None,
    exoskeleton: Optional[PathLike] = None,
    *,
    mode: str = "dynamic",
    method: str = "exoforge",
) -> TorqueResult:
    """Hip, knee and ankle torques (N·m) and powers (W) of a person over one stride.

    Args:
        person: the person (default: the motion's trial subject).
        motion: a :class:`Motion` (``exoforge.motion.load``), a bundled name or a file
            (default ``"winter-walking"``).
        exoskeleton: an exoskeleton TOML file, ``"example"`` for the bundled example, or None.
        mode: ``"dynamic"`` or ``"static"``.
        method: ``"exoforge"`` (measured GRF, else estimated from the kinematics), ``"support-swing"`` (the paper's model) or ``"kavalieros2022"`` (the paper's printed equations).
    """
    study = _study(person, motion, exoskeleton, mode, method)
    return TorqueResult(json.loads(_native.torques(study)))


@dataclass(frozen=True)
class Check:
    """One actuator check of a candidate.

    Attributes:
        name: the check (``"peak_torque"``, ``"winding_temperature"``, …).
        value, limit: the demand and what the part allows, in ``unit``.
        margin: fraction of the limit left (temperatures: of the allowed rise); < 0 fails.
        status: ``"pass"``, ``"fail"``, ``"not_checked"``, ``"missing_data"`` or
            ``"not_applicable"``.
        missing: the catalog fields the check lacks; note: how it was checked.
    """

    name: str
    value: Optional[float]
    limit: Optional[float]
    margin: Optional[float]
    unit: str
    status: str
    missing: str
    note: str

    @property
    def passed(self) -> bool:
        """True when the check passed."""
        return self.status == "pass"


@dataclass
class DesignJoint:
    """One design joint's result: requirement, chosen motor and gearbox, every check.

    Attributes:
        joint, assistance_fraction, safety_factor: the joint and its design factors.
        requirements: peak/RMS/cube-mean torque (N·m), speeds (rad/s), powers (W), work (J)
            with the chosen actuators on the model.
        motor, gearbox, ratio, mass_kg, price, min_margin, limiting_check: the choice
            (``motor`` is ``"NONE PASSES"`` when no candidate passes).
        candidates, passed: how many candidates were checked and passed.
        checks: every check of the chosen candidate (:class:`Check`).
        metadata: the CLI's per-joint JSON (top, Pareto front, ratio study, …).
    """

    joint: str
    assistance_fraction: float
    safety_factor: float
    requirements: Dict[str, float]
    motor: str
    gearbox: Optional[str]
    ratio: Optional[float]
    mass_kg: Optional[float]
    price: Optional[float]
    min_margin: Optional[float]
    limiting_check: Optional[str]
    candidates: int
    passed: int
    checks: List[Check]
    metadata: Dict[str, Any] = field(repr=False)


class DesignResult:
    """A drivetrain design (``exoforge design``).

    Attributes:
        joints: one :class:`DesignJoint` per design joint.
        rows: the CLI's table rows (dicts); metadata: the CLI's JSON metadata (settings,
            catalog, mass feedback, joints); notes; title.
        verified: the design passes every check with its own mass on the model.
    """

    def __init__(self, d: Dict[str, Any]):
        self._d = d
        self.title: str = d["title"]
        self.notes: List[str] = d["notes"]
        self.rows: List[Dict[str, Any]] = d["rows"]
        self.metadata: Dict[str, Any] = d["metadata"]
        self.joints: List[DesignJoint] = []
        for row, meta in zip(self.rows, self.metadata["joints"]):
            chosen = meta.get("chosen") or {}
            self.joints.append(
                DesignJoint(
                    joint=row["joint"],
                    assistance_fraction=row["assistance_fraction"],
                    safety_factor=row["safety_factor"],
                    requirements=meta["requirements"],
                    motor=row["motor"],
                    gearbox=row["gearbox"],
                    ratio=row["ratio"],
                    mass_kg=row["mass_kg"],
                    price=row["price"],
                    min_margin=row["min_margin"],
                    limiting_check=row["limiting_check"],
                    candidates=row["candidates"],
                    passed=row["passed"],
                    checks=[Check(**c) for c in chosen.get("checks", [])],
                    metadata=meta,
                )
            )

    @property
    def verified(self) -> bool:
        """True when the final design passes every check with its own mass on the model."""
        return bool(self.metadata["mass_feedback"]["verified"])

    def to_dict(self) -> Dict[str, Any]:
        """Title, notes, rows and metadata as in ``exoforge design --format json``."""
        return self._d

    def table(self) -> Table:
        """The CLI's table: one row per joint."""
        return Table.from_rows(self.rows)

    def to_pandas(self):
        """The table as a :class:`pandas.DataFrame` (needs pandas)."""
        return self.table().to_pandas()

    as_dataframe = to_pandas

    def __repr__(self) -> str:
        parts = ", ".join(f"{j.joint}: {j.motor} + {j.gearbox}" for j in self.joints)
        return f"DesignResult({parts}; verified={self.verified})"


def design(
    config: Optional[PathLike] = None,
    *,
    catalog: Optional[PathLike] = None,
    bundled: bool = False,
    strict_data: bool = False,
    allow_uncertain_identity: bool = False,
    rank_by: Optional[str] = None,
    top_k: Optional[int] = None,
) -> DesignResult:
    """Motor and gearbox for each joint (``exoforge design``).

    Args:
        config: a design TOML (data/examples/design.toml); None: the bundled defaults.
        catalog: the catalog file (default: the config's, else ``$EXOFORGE_CATALOG``, else the
            user's catalog); bundled: the pristine bundled rows instead.
        strict_data: sourced catalog figures only; allow_uncertain_identity: also rows whose
            identity is uncertain.
        rank_by: ``"mass"``, ``"price"`` or ``"margin"``; top_k: candidates listed per joint.
    """
    return DesignResult(
        json.loads(
            _native.design(
                config=_path(config),
                catalog=_path(catalog),
                bundled=bundled,
                strict_data=strict_data,
                allow_uncertain_identity=allow_uncertain_identity,
                rank_by=rank_by,
                top_k=top_k,
            )
        )
    )


class HydraulicResult:
    """Hydraulic cylinders (or rotary vane motors) on hip, knee and ankle (``exoforge hydraulic``).

    Attributes:
        joints: per joint, the CLI's summary row (stroke_motion_mm, peak_pressure_MPa,
            peak_flow_Lpmin, bore_mm, checks, …).
        series: the ``--series`` table (``time_s``, ``hip_length_mm``, ``hip_pressure_MPa``, …).
        supply_MPa: the supply pressure; metadata: peak velocities, total peak flow (L/min).
    """

    def __init__(self, d: Dict[str, Any]):
        self._d = d
        self.title: str = d["title"]
        self.notes: List[str] = d["notes"]
        self.supply_MPa: float = d["supply_MPa"]
        self.joints: List[Dict[str, Any]] = d["rows"]
        self.series = Table.from_rows(d["series"])
        self.metadata: Dict[str, Any] = d["metadata"]

    def to_dict(self) -> Dict[str, Any]:
        """Title, notes, rows (summary), series and metadata."""
        return self._d

    def table(self) -> Table:
        """The per-joint summary as a table."""
        return Table.from_rows(self.joints)

    def to_pandas(self):
        """The per-joint summary as a :class:`pandas.DataFrame` (``series.to_pandas()`` for
        the samples)."""
        return self.table().to_pandas()

    as_dataframe = to_pandas


def hydraulic(
    person: Optional[Person] = None,
    motion: Union[Motion, PathLike, None] = None,
    exoskeleton: Optional[PathLike] = None,
    *,
    geometry: Optional[PathLike] = None,
    pressure_MPa: Optional[float] = None,
    catalog: Optional[PathLike] = None,
    bundled: bool = False,
    mode: str = "dynamic",
    method: str = "exoforge",
) -> HydraulicResult:
    """Hydraulic actuation over the stride: length, velocity, moment arm, pressure, flow,
    power, stroke, checks and bore sizing.

    Args:
        person, motion, exoskeleton, mode, method: as for :func:`torques`.
        geometry: cylinder geometry TOML (data/examples/hydraulic_leg.toml); default: the
            bundled leg layout scaled to the person.
        pressure_MPa: supply pressure (MPa); default: the geometry's, else 8 MPa.
        catalog, bundled: as for :func:`design`.
    """
    study = _study(person, motion, exoskeleton, mode, method)
    return HydraulicResult(
        json.loads(
            _native.hydraulic(
                study,
                geometry=_path(geometry),
                pressure_mpa=pressure_MPa,
                catalog=_path(catalog),
                bundled=bundled,
            )
        )
    )


class PopulationResult:
    """Requirements over many people (``exoforge population``), or one shard of them.

    Attributes:
        statistics: ``{group: {statistic: {metric: value}}}``: groups ``female``, ``male``
            (or a subjects-file column) and ``all``; statistics N, mean, SD, min, max,
            P5…P95, ``covering P95``, ``paper rule max + SD``; metrics
            ``hip_peak_torque_Nm``, ``knee_rms_torque_Nm``, ``ankle_peak_power_W``, ….
        percentile_accuracy: ``{"method": "exact"}`` or ``{"method": "sketch",
            "relative_accuracy": α}`` (each percentile within α·|P| of the exact one).
        coverage: the actuator set's coverage (share, 95 % CI, binding check, scale), or None.
        subjects: how many people; shard: ``{index, count, start, end, total}``.
        part: the mergeable statistics as the CLI's part-file JSON (``save`` writes it;
            ``exoforge population merge`` and :func:`population_merge` read it).
    """

    def __init__(self, d: Dict[str, Any]):
        self._d = d
        self.notes: List[str] = d["notes"]
        self.metadata: Dict[str, Any] = d["metadata"]
        self.statistics: Dict[str, Dict[str, Dict[str, float]]] = self.metadata["statistics"]
        self.percentile_accuracy: Dict[str, Any] = self.metadata["percentile_accuracy"]
        self.coverage: Optional[Dict[str, Any]] = self.metadata.get("coverage")
        self.subjects: int = self.metadata["subjects"]
        self.shard: Dict[str, int] = self.metadata["shard"]
        self.part: str = d["part"]

    def save(self, path: PathLike) -> None:
        """Writes the part file (the CLI's ``--part FILE``)."""
        with open(path, "w", encoding="utf-8") as f:
            f.write(self.part)

    def to_dict(self) -> Dict[str, Any]:
        """Notes and metadata (statistics, coverage, subjects, shard) as in the CLI's JSON."""
        return {"notes": self.notes, "metadata": self.metadata}

    def table(self) -> Table:
        """The CLI's table: a block of rows per group (``group``, ``statistic``, metrics…)."""
        rows = [
            {"group": g, "statistic": s, **values}
            for g, block in self.statistics.items()
            for s, values in block.items()
        ]
        return Table.from_rows(rows)

    def to_pandas(self):
        """The table as a :class:`pandas.DataFrame` (needs pandas)."""
        return self.table().to_pandas()

    as_dataframe = to_pandas

    def __repr__(self) -> str:
        sh = self.shard
        return f"PopulationResult({self.subjects} subjects, shard {sh['index']}/{sh['count']})"


def population(
    *,
    sample: Optional[int] = None,
    subjects: Optional[PathLike] = None,
    seed: int = 1,
    sex: str = "both",
    male_share: float = 0.5,
    source: str = "nhanes",
    sampling: str = "lognormal",
    group_by: Optional[str] = None,
    skip_invalid: bool = False,
    motion: Union[Motion, PathLike, None] = None,
    mode: str = "dynamic",
    exoskeleton: Optional[PathLike] = None,
    bsp: str = "de-leva",
    actuators: Optional[Mapping[str, Mapping[str, float]]] = None,
    actuators_for: Optional[Tuple[str, float, float]] = None,
    coverage: float = 0.95,
    shard: Optional[Tuple[int, int]] = None,
    threads: Optional[int] = None,
) -> PopulationResult:
    """Joint requirements of many people (sampled or from a file), statistics per group, and
    the coverage of an actuator set.

    Args:
        sample: sample this many people (each from its own random stream of (seed, i)), or
        subjects: a CSV file (sex, stature_m, body_mass_kg, …).
        sex, male_share, source (``"nhanes"``/``"ansur"``), sampling
            (``"lognormal"``/``"empirical"``): the sampled population.
        motion: as for :func:`torques` (its ``cycle_duration_s`` and ``toe_off_pct`` apply).
        actuators: limits per joint, ``{"hip": {"peak_torque_Nm": …, "rms_torque_Nm": …,
            "peak_speed_radps": …, "peak_power_W": …}, …}``; or actuators_for
            ``("male", 1.738, 85.0)``: a set sized exactly for that person.
        coverage: the target share of the covering requirement (0 < share < 1).
        shard: ``(I, N)``: only shard I of N (contiguous subject indices, the same subjects as
            in one run); merge the shards' results with :func:`population_merge`.
        threads: worker threads (default all cores).
    """
    m = as_motion(motion)
    return PopulationResult(
        json.loads(
            _native.population(
                subjects=_path(subjects),
                sample=sample,
                seed=seed,
                sex=sex,
                male_share=male_share,
                source=source,
                sampling=sampling,
                group_by=group_by,
                skip_invalid=skip_invalid,
                motion=m.name_or_path,
                cycle_duration_s=m.cycle_duration_s,
                toe_off_pct=m.toe_off_pct,
                mode=mode,
                exoskeleton=_path(exoskeleton),
                bsp=bsp,
                actuators=None
                if actuators is None
                else {j: dict(v) for j, v in actuators.items()},
                actuators_for=actuators_for,
                coverage_share=coverage,
                shard=None if shard is None else (int(shard[0]), int(shard[1])),
                threads=threads,
            )
        )
    )



def population_merge(
    parts: Sequence[Union[PopulationResult, PathLike]], *, coverage: float = 0.95
) -> PopulationResult:
    """The statistics of the whole population from the results (or part files, or part JSON
    texts) of every shard of one study, once each, in any order (``exoforge population merge``).

    Counts, minima and maxima are exact, means and SDs those of one run to rounding; percentiles
    as ``percentile_accuracy`` says. Parts of another study or a shard given twice raise
    :class:`InputError`.
    """
    texts: List[str] = []
    for p in parts:
        if isinstance(p, PopulationResult):
            texts.append(p.part)
        elif isinstance(p, str) and p.lstrip().startswith("{"):
            texts.append(p)
        else:
            with open(p, encoding="utf-8") as f:
                texts.append(f.read())
    return PopulationResult(json.loads(_native.population_merge(texts, coverage_share=coverage)))


class Catalog:
    """The actuator catalog (SQLite): the same file as ``exoforge catalog``.

    ``Catalog()`` is ``$EXOFORGE_CATALOG``, else the user's catalog (created from the bundled
    data on first use); ``Catalog(path)`` that file (created if missing). Units are SI in
    every column name; datasheet units are accepted on input (``nominal_torque_mNm``,
    ``no_load_speed_rpm``, ``mass_g``, …).
    """

    def __init__(self, path: Optional[PathLike] = None):
        self.path: Optional[str] = _path(path)

    def list(self, kind: Optional[str] = None, where: Optional[str] = None) -> Table:
        """Parts of ``kind`` (motor, gearbox, cylinder, rotary-hydraulic, spring, or a kind such
        as brushless, strain-wave; comma-separated) matching ``where`` (e.g.
        ``"nominal_torque_Nm > 0.5 and mass_kg < 1"``): category, every column, origin."""
        d = json.loads(_native.catalog_list(self.path, kind=kind, where=where))
        return Table.from_rows(d["rows"], d["columns"])

    def parts(self, kind: Optional[str] = None, where: Optional[str] = None) -> List[Dict[str, Any]]:
        """As :meth:`list`, one dict per part (only its own table's columns)."""
        return json.loads(_native.catalog_list(self.path, kind=kind, where=where))["rows"]

    def add(
        self,
        fields: Optional[Mapping[str, Any]] = None,
        *,
        kind: Optional[str] = None,
        from_file: Optional[PathLike] = None,
    ) -> Dict[str, Any]:
        """Adds a part from ``fields`` (``{"part": "…", "nominal_torque_mNm": 444, …}``)
        and/or a TOML file; returns the part as stored."""
        pairs = [(k, _text(v)) for k, v in (fields or {}).items()]
        return json.loads(
            _native.catalog_add(self.path, kind=kind, fields=pairs, from_file=_path(from_file))
        )

    def import_csv(
        self,
        file: PathLike,
        *,
        kind: Optional[str] = None,
        delimiter: str = ",",
        decimal_comma: bool = False,
        defaults: Optional[Mapping[str, Any]] = None,
        replace: bool = False,
    ) -> Dict[str, Any]:
        """Imports a CSV file, every row or none (``exoforge catalog import``): rows,
        by_category, replaced, layout, blank_rows."""
        return json.loads(
            _native.catalog_import(
                os.fspath(file),
                self.path,
                kind=kind,
                delimiter=delimiter,
                decimal_comma=decimal_comma,
                defaults=[(k, _text(v)) for k, v in (defaults or {}).items()],
                replace=replace,
            )
        )

    def export_csv(
        self, file: PathLike, *, kind: Optional[str] = None, where: Optional[str] = None
    ) -> int:
        """Exports parts to a CSV file in SI units (it imports back to the same rows); returns
        the number of rows."""
        return _native.catalog_export(os.fspath(file), self.path, kind=kind, where=where)

    # ``import`` is a keyword: ``catalog.import_csv`` / ``catalog.export_csv`` are the names.

    def __repr__(self) -> str:
        return f"Catalog({self.path!r})"


def _text(v: Any) -> str:
    return "" if v is None else str(v)
