"""Type stubs of the compiled module ``exoforge._native`` (JSON text in, JSON text out; the
package's Python half is the API: see ``exoforge``)."""

from typing import List, Mapping, Optional, Sequence, Tuple

__version__: str

class InputError(ValueError):
    """Bad input: the message names the file or field, the value and what is allowed."""

class InternalError(RuntimeError):
    """Exoforge's own failure."""

class StudyArgs:
    """A study's inputs (person, motion, exoskeleton, options); lengths in m, masses in kg."""

    def __init__(
        self,
        *,
        sex: Optional[str] = None,
        stature_m: Optional[float] = None,
        mass_kg: Optional[float] = None,
        bsp: str = "de-leva",
        bsp_table: Optional[str] = None,
        lengths_m: Sequence[Tuple[str, float]] = (),
        trunk: str = "single",
        motion: str = "winter-walking",
        side: str = "right",
        cycle_duration_s: Optional[float] = None,
        cutoff_hz: float = 6.0,
        grf: Optional[str] = None,
        external_loads: Optional[str] = None,
        time_scale: Optional[float] = None,
        walking_speed_mps: Optional[Tuple[float, float]] = None,
        heel_strike_pct: Optional[float] = None,
        toe_off_pct: Optional[float] = None,
        exoskeleton: Optional[str] = None,
        mode: str = "dynamic",
        method: str = "exoforge",
    ) -> None: ...

def torques(study: StudyArgs) -> str: ...
def motion_load(study: StudyArgs) -> str: ...
def motion_list() -> str: ...
def design(
    *,
    config: Optional[str] = None,
    catalog: Optional[str] = None,
    bundled: bool = False,
    strict_data: bool = False,
    allow_uncertain_identity: bool = False,
    rank_by: Optional[str] = None,
    top_k: Optional[int] = None,
) -> str: ...
def hydraulic(
    study: StudyArgs,
    *,
    geometry: Optional[str] = None,
    pressure_mpa: Optional[float] = None,
    catalog: Optional[str] = None,
    bundled: bool = False,
) -> str: ...
def control_simulate(config: Optional[str] = None, *, experiment: Optional[str] = None, force: bool = False) -> str: ...
def catalog_list(path: Optional[str] = None, *, kind: Optional[str] = None, where: Optional[str] = None) -> str: ...
def catalog_add(
    path: Optional[str] = None,
    *,
    kind: Optional[str] = None,
    fields: Sequence[Tuple[str, str]] = (),
    from_file: Optional[str] = None,
) -> str: ...
def catalog_import(
    file: str,
    path: Optional[str] = None,
    *,
    kind: Optional[str] = None,
    delimiter: str = ",",
    decimal_comma: bool = False,
    defaults: Sequence[Tuple[str, str]] = (),
    replace: bool = False,
) -> str: ...
def catalog_export(file: str, path: Optional[str] = None, *, kind: Optional[str] = None, where: Optional[str] = None) -> int: ...
def population(
    *,
    subjects: Optional[str] = None,
    sample: Optional[int] = None,
    seed: int = 1,
    sex: str = "both",
    male_share: float = 0.5,
    source: str = "nhanes",
    sampling: str = "lognormal",
    group_by: Optional[str] = None,
    skip_invalid: bool = False,
    motion: str = "winter-walking",
    cycle_duration_s: Optional[float] = None,
    toe_off_pct: Optional[float] = None,
    mode: str = "dynamic",
    exoskeleton: Optional[str] = None,
    bsp: str = "de-leva",
    actuators: Optional[Mapping[str, Mapping[str, float]]] = None,
    actuators_for: Optional[Tuple[str, float, float]] = None,
    coverage_share: float = 0.95,
    shard: Optional[Tuple[int, int]] = None,
    threads: Optional[int] = None,
) -> str: ...
def population_merge(parts: Sequence[str], *, coverage_share: float = 0.95) -> str: ...
