"""Type stubs of the compiled extension herringbone._native (see src/lib.rs)."""

from typing import Any, Dict, List, Mapping, Optional, Union
import os

import numpy as np
import numpy.typing as npt

__version__: str
build_profile: str
"""``"release"`` or ``"dev"``: the Cargo profile that built this extension."""


class InputError(ValueError):
    """A value of the case (or of a call) is not allowed."""

    key: str
    """The user's dotted case key, e.g. ``pair.helix_angle_deg``."""
    value: str
    """The value as given."""
    allowed: str
    """What is allowed, e.g. ``must be in [0, 45)``."""

class SolverError(RuntimeError):
    """A numerical method failed (the message gives the time and the state)."""

class Case:
    """A herringbone case: the TOML text of a case file and its source."""

    def __init__(self, text: str, source: str = "<python>") -> None: ...
    @staticmethod
    def load(path: Union[str, "os.PathLike[str]"]) -> "Case":
        """Read a case file (TOML) and check its section names."""
    @staticmethod
    def from_toml(text: str, source: str = "<python>") -> "Case":
        """A case from TOML text."""
    @staticmethod
    def from_dict(d: Mapping[str, Any], source: str = "<dict>") -> "Case":
        """A case from a dict of sections, as the TOML file would read."""
    @staticmethod
    def builtin() -> "Case":
        """The built-in example: paper 000's 17/44 marine pair."""
    def with_values(self, values: Mapping[str, Union[float, int, str, bool]]) -> "Case":
        """A copy with ``{"dotted.key": value}`` set."""
    def to_dict(self) -> Dict[str, Any]:
        """The case as a dict of sections."""
    @property
    def text(self) -> str:
        """The TOML text."""
    @property
    def source(self) -> str:
        """Where the case came from (path, ``<dict>``, built-in name)."""
    def point_key(self, analysis: str = "simulate",
                  forces: Optional[Union[str, "os.PathLike[str]"]] = None) -> str:
        """This case's key as a sweep point of ``analysis`` (its file is
        ``points/<key>.json``; the key the CLI's ``sweep`` uses)."""

class Outcome:
    """The compiled outcome (wrapped by :class:`herringbone.Outcome`)."""

    @property
    def kind(self) -> str: ...
    @property
    def summary(self) -> Dict[str, Any]: ...
    def to_json(self) -> str: ...
    @property
    def series(self) -> Dict[str, npt.NDArray[np.float64]]: ...
    def write(self, out_dir: Union[str, "os.PathLike[str]"]) -> None: ...
    @property
    def text(self) -> str: ...
    @property
    def warnings(self) -> List[str]: ...
    @property
    def assumptions(self) -> List[str]: ...

def run(case: Case, analysis: str = "simulate", forces: Optional[str] = None,
        command_line: Optional[List[str]] = None) -> Outcome:
    """Run ``analysis`` on ``case`` with the GIL released."""

def analyses() -> List[str]:
    """The analysis names ``run`` takes."""

def run_point(case: Case, values: Mapping[str, float], analysis: str = "simulate",
              out: Optional[Union[str, "os.PathLike[str]"]] = None,
              command_line: Optional[List[str]] = None,
              forces: Optional[Union[str, "os.PathLike[str]"]] = None) -> Dict[str, Any]:
    """Run one sweep point as ``herringbone sweep`` does (GIL released): with ``out``,
    resumed from or written to ``out/points/<key>.json``. Returns ``{"key", "kind",
    "set", "result", "error", "error_kind", "resumed", "warnings"}``."""

def clean_points(out: Union[str, "os.PathLike[str]"]) -> int:
    """Remove temporary files that dead writers left in ``out/points/``."""

def rust_call_loop(case: Case, analysis: str = "simulate", n: int = 1) -> None:
    """The Rust call alone (``Inputs::from_case`` + ``run``), ``n`` times, GIL
    released: the reference of python/benches/overhead.py."""

class SweepDir:
    """An output directory held by a Python-driven sweep (see ``open_sweep_dir``)."""

    def close(self) -> None: ...
    def __enter__(self) -> "SweepDir": ...
    def __exit__(self, *exc: Any) -> bool: ...

def open_sweep_dir(case: Case, grid: List[Any], out: Union[str, "os.PathLike[str]"],
                   analysis: str = "simulate", command_line: Optional[List[str]] = None,
                   forces: Optional[Union[str, "os.PathLike[str]"]] = None) -> SweepDir:
    """Take ``out`` for a sweep of ``grid`` (``[(key, [values])]``) as
    ``herringbone sweep --out`` takes its directory (checked, locked, points/ made)."""

def check_sweep(case: Case, grid: List[Any], analysis: str = "simulate",
                forces: Optional[Union[str, "os.PathLike[str]"]] = None) -> int:
    """Refuse the sweep of ``grid`` (``[(key, [values])]``) as ``herringbone sweep``
    refuses it, with its message (``InputError``); returns the number of points."""

def commit_sweep(held: SweepDir, case: Case, grid: List[Any], resumed: List[bool],
                 analysis: str = "simulate", command_line: Optional[List[str]] = None,
                 forces: Optional[Union[str, "os.PathLike[str]"]] = None,
                 files: Optional[List[Any]] = None) -> Dict[str, Any]:
    """Write the files of ``herringbone sweep --out`` (and ``files``, ``[(name, bytes)]``)
    into the held directory as one run; returns the ``summary.json`` object."""

def tolerance_summary(case: Case, grade: int, seed: int, points_json: str) -> str:
    """The statistics of a tolerance study as JSON text (the CLI's ``tolerance.json``;
    ``herringbone::tolerance::summarize_study``, GIL released). ``case`` has its
    ``deviations.grade``/``deviations.seed`` set; ``points_json`` is a JSON list of
    ``{"sample": i, "result": {...} | null, "error": str | null}``, one per sample.
    Each result is first completed with the sample's peak root stress (ISO 6336-3,
    K_v from its ``dynamic_factor``) and, for an analysis without its own (the 6-DOF
    and torsional models; the 12-DOF reports them), quasi-static peak bearing forces.
    Raises
    :class:`InputError` for a bad grade or seed or malformed ``points_json``."""
