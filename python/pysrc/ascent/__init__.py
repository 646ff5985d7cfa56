"""ascent: launch-vehicle flights, Monte Carlos and design optimisations from Python.

A thin layer over the Rust library the ``ascent`` command line is built on: every call reads,
validates, flies and writes exactly as its command does (``to_files`` writes the command's files,
byte for byte), and returns its tables as pandas DataFrames when pandas is installed, else as
dicts of NumPy arrays.

>>> import ascent
>>> problem = ascent.load("problems/aerobee150a.json")
>>> problem.set("launch.elevation_deg", 84.0)
>>> flight = ascent.simulate(problem)
>>> flight.summary["apogee_altitude_m"]
>>> mc = ascent.montecarlo(problem, samples=1000, seed=1)
>>> mc.statistics["outputs"]["apogee_altitude_m"]

No call holds the GIL while it flies. Batches (Monte Carlos, optimisations, sweeps) run one at a
time in a process: one started from another thread waits for the running one. Ctrl-C stops a Monte Carlo, an optimisation or a sweep as it
stops the command line and raises :class:`Interrupted`, whose ``result`` holds the finished work.
Bad input raises :class:`ProblemError`, whose ``errors`` list every JSON path, value and rule.
"""

from __future__ import annotations

import csv
import functools
import io
import json
import os
import warnings as _warnings
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np

from . import _ascent
from ._ascent import ProblemError, RunError

try:  # pandas is optional: without it tables are dicts of NumPy arrays.
    import pandas as _pd
except ImportError:  # pragma: no cover - exercised in a venv without pandas
    _pd = None

#: How pandas reads a CSV's numbers back to the last bit: `round_trip` before pandas 3 (whose
#: default parser may be one unit in the last place off), the default since (where the argument
#: is deprecated).
_EXACT = (
    {"float_precision": "round_trip"}
    if _pd is not None and int(_pd.__version__.split(".")[0]) < 3
    else {}
)

__version__: str = _ascent.__version__

__all__ = [
    "AscentWarning",
    "Flight",
    "Interrupted",
    "MonteCarlo",
    "Optimum",
    "Pareto",
    "Problem",
    "ProblemError",
    "RunError",
    "load",
    "montecarlo",
    "optimise",
    "pareto",
    "simulate",
]

PathLike = Union[str, "os.PathLike[str]"]
#: A table: a pandas DataFrame when pandas is installed, else a dict of NumPy arrays.
Table = Any


class AscentWarning(UserWarning):
    """A plausibility warning on a problem (the command line prints these; ``--strict`` refuses)."""


class Interrupted(KeyboardInterrupt):
    """Ctrl-C stopped a run as it stops the command line; ``result`` holds the finished work.

    A :class:`MonteCarlo` of the flights done, the :class:`Optimum` at the best point found (not
    verified), or the :class:`Pareto` of the points done.
    """

    def __init__(self, message: str, result: Any = None) -> None:
        super().__init__(message)
        self.result = result


def _json_default(value: Any) -> Any:
    """NumPy scalars and arrays as JSON."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not a JSON value")


def _to_json(value: Any, path: str) -> str:
    """A value as JSON text, or a ProblemError naming the path (NaN and infinity are not JSON)."""
    try:
        return json.dumps(value, allow_nan=False, default=_json_default)
    except (TypeError, ValueError) as e:
        err = ProblemError(f"`{path}`: found {value!r}; allowed: a JSON value ({e})")
        err.errors = [
            {
                "path": path,
                "found": repr(value),
                "allowed": "a JSON value: finite numbers, strings, bools, None, lists, dicts",
                "message": f"`{path}`: found {value!r}; allowed: a JSON value",
            }
        ]
        raise err from None


def _columns_table(columns: Dict[str, np.ndarray]) -> Table:
    return _pd.DataFrame(columns) if _pd is not None else columns


def _csv_table(data: bytes) -> Table:
    """A CSV the library wrote, as a table (numbers read back to the last bit)."""
    if _pd is not None:
        return _pd.read_csv(io.BytesIO(data), **_EXACT)
    rows = list(csv.reader(io.StringIO(data.decode("utf-8"))))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    out: Dict[str, np.ndarray] = {}
    for k, name in enumerate(header):
        cells = [r[k] if k < len(r) else "" for r in body]
        out[name] = _csv_column(cells)
    return out


def _csv_column(cells: List[str]) -> np.ndarray:
    if cells and all(c in ("true", "false") for c in cells):
        return np.array([c == "true" for c in cells], dtype=bool)
    try:
        if cells and all(c != "" and c.lstrip("-").isdigit() for c in cells):
            return np.array([int(c) for c in cells], dtype=np.int64)
        return np.array([float(c) if c != "" else np.nan for c in cells], dtype=np.float64)
    except ValueError:
        return np.array(cells, dtype=object)


def _rows_table(rows: List[Dict[str, Any]]) -> Table:
    if _pd is not None:
        return _pd.DataFrame(rows)
    if not rows:
        return {}
    return {k: np.array([r.get(k) for r in rows]) for k in rows[0]}


class Problem:
    """A problem file or dict, read, typed and validated as every command reads it.

    Change it with :meth:`set`; every change is validated at once, and a change that is refused
    (``ProblemError``) leaves the problem as it was.
    """

    def __init__(self, problem: Union[PathLike, Mapping[str, Any], "_ascent.Problem"]) -> None:
        """A problem from a file path or a dict (as :func:`load` reads them)."""
        if isinstance(problem, _ascent.Problem):
            self._native = problem
        else:
            self._native = load(problem, _stacklevel=3)._native

    @property
    def name(self) -> str:
        """The problem's ``name``."""
        return self._native.name

    @property
    def source(self) -> str:
        """The file it was read from, or the name it was given."""
        return self._native.source

    @property
    def overrides(self) -> List[Tuple[str, float]]:
        """The numbers set, as ``(path, value)`` pairs: the command line's ``--set``."""
        return list(self._native.overrides)

    @property
    def warnings(self) -> List[Tuple[str, str]]:
        """Plausibility warnings as ``(path, message)`` pairs."""
        return list(self._native.warnings)

    def set(self, path: str, value: Any) -> "Problem":
        """Set the value at a dotted JSON path (``launch.elevation_deg``,
        ``vehicle.stages.0.dry_mass_kg``); returns the problem, so calls chain.

        A number is applied as ``--set path=value`` applies it (a field left at its default may be
        set) and recorded in the outputs as an override; any other value (a string, a list, a
        dict, a bool, None) replaces the JSON at the path.
        """
        path = path.strip()
        if not path:
            err = ProblemError("set: an empty path; allowed: a dotted JSON path such as launch.elevation_deg")
            err.errors = [{"path": "", "found": "''", "allowed": "a dotted JSON path", "message": str(err)}]
            raise err
        if isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
            value, (bool, np.bool_)
        ):
            self._native = self._native.with_number(path, float(value))
        else:
            self._native = self._native.with_json(path, _to_json(value, path))
        return self

    def to_dict(self) -> Dict[str, Any]:
        """The problem's JSON as flown (the numbers set applied)."""
        return json.loads(self._native.to_json())

    def copy(self) -> "Problem":
        """An independent copy."""
        return Problem(self._native)

    def __repr__(self) -> str:
        return repr(self._native)


def load(
    problem: Union[PathLike, Mapping[str, Any], Problem],
    *,
    strict: bool = False,
    folder: Optional[PathLike] = None,
    _stacklevel: int = 2,
) -> Problem:
    """Read a problem: a file path, a dict (its relative files read from ``folder``, default the
    working directory), or a :class:`Problem` (copied).

    Raises :class:`ProblemError` listing every path, value and rule the file breaks. Plausibility
    warnings are issued as :class:`AscentWarning`; with ``strict`` they are a ``ProblemError``.
    """
    if isinstance(problem, Problem):
        out = problem.copy()
    elif isinstance(problem, Mapping):
        name = str(problem.get("name", "<dict>"))
        where = os.fspath(folder) if folder is not None else os.getcwd()
        out = Problem(_ascent.Problem.from_json(_to_json(problem, ""), name, where))
    else:
        out = Problem(_ascent.Problem.from_path(os.fspath(problem)))
    if out.warnings and strict:
        lines = [f"`{p}`: {m}" for p, m in out.warnings]
        err = ProblemError(
            f"{out.source}: {len(lines)} plausibility warning(s), refused under strict:\n  - "
            + "\n  - ".join(lines)
        )
        err.errors = [
            {"path": p, "found": None, "allowed": None, "message": f"`{p}`: {m}"}
            for p, m in out.warnings
        ]
        raise err
    for p, m in out.warnings:
        _warnings.warn(f"{out.source}: `{p}`: {m}", AscentWarning, stacklevel=_stacklevel)
    return out


def _problem(problem: Union[PathLike, Mapping[str, Any], Problem]) -> Problem:
    return problem if isinstance(problem, Problem) else load(problem, _stacklevel=4)


class Flight:
    """A flown problem: status, summary, events, trajectory and orbit, and the files of
    ``ascent simulate``."""

    def __init__(self, native: "_ascent.Flight") -> None:
        self._native = native
        self._summary: Optional[Dict[str, Any]] = None

    @property
    def status(self) -> str:
        """How the flight ended: ``impact``, ``orbit``, ``time_limit``, ... (``summary.json``)."""
        return self._native.status

    @property
    def message(self) -> Optional[str]:
        """Why, for a flight that failed."""
        return self._native.message

    @property
    def summary(self) -> Dict[str, Any]:
        """``summary.json`` as a dict (SI units, named in each key)."""
        if self._summary is None:
            self._summary = json.loads(self._native.summary_json())
        return self._summary

    @property
    def orbit(self) -> Dict[str, Any]:
        """The final state's osculating orbit (``summary["orbit"]``)."""
        return self.summary["orbit"]

    @functools.cached_property
    def events(self) -> Table:
        """One row per event (``events.csv``)."""
        return _rows_table(json.loads(self._native.events_json()))

    @functools.cached_property
    def trajectory(self) -> Table:
        """One row per output interval and per event (``trajectory.csv``'s columns, bit for
        bit; a value that is not finite is NaN): a DataFrame, or a dict of NumPy arrays without
        pandas."""
        cols: Dict[str, np.ndarray] = {}
        for name, kind, data in self._native.trajectory_columns():
            dtype = "<i8" if kind == "i" else "<f8"
            cols[name] = np.frombuffer(data, dtype=dtype).copy()
        return _columns_table(cols)

    def to_files(self, folder: PathLike) -> List[Path]:
        """Write what ``ascent simulate`` writes into ``folder`` (atomically); the paths written."""
        names = self._native.to_files(os.fspath(folder))
        return [Path(folder) / n for n in names]

    def __repr__(self) -> str:
        return repr(self._native)


def simulate(problem: Union[PathLike, Mapping[str, Any], Problem]) -> Flight:
    """Fly a problem as ``ascent simulate`` flies it (the GIL released during the flight)."""
    p = _problem(problem)
    return Flight(_ascent.simulate(p._native))


class MonteCarlo:
    """A problem flown under its dispersions: ``samples`` (``samples.csv``), ``statistics``
    (``statistics.json``) and the files of ``ascent montecarlo``."""

    def __init__(self, native: "_ascent.MonteCarlo", interrupted: bool) -> None:
        self._native = native
        self.interrupted = interrupted
        self._statistics: Optional[Dict[str, Any]] = None

    @functools.cached_property
    def samples(self) -> Table:
        """One row per sample: its dispersed inputs, status, outputs and impact points."""
        return _csv_table(self._native.samples_csv())

    @property
    def statistics(self) -> Dict[str, Any]:
        """Moments and percentiles, probabilities with Wilson intervals, footprints, variance."""
        if self._statistics is None:
            self._statistics = json.loads(self._native.statistics_json())
        return self._statistics

    @property
    def flown(self) -> int:
        """Samples flown (fewer than asked after Ctrl-C)."""
        return self._native.counts[1]

    def to_files(self, folder: PathLike) -> List[Path]:
        """Write what ``ascent montecarlo`` writes into ``folder``; the paths written."""
        return [Path(folder) / n for n in self._native.to_files(os.fspath(folder))]

    def __repr__(self) -> str:
        asked, flown = self._native.counts
        return f"MonteCarlo({flown} of {asked} samples{', interrupted' if self.interrupted else ''})"


def montecarlo(
    problem: Union[PathLike, Mapping[str, Any], Problem],
    samples: Optional[int] = None,
    seed: Optional[int] = None,
    threads: Optional[int] = None,
) -> MonteCarlo:
    """Fly a problem under its dispersions as ``ascent montecarlo`` does: the same draws for the
    same seed whatever ``threads`` (default one per core). ``samples`` and ``seed`` default to the
    problem's ``montecarlo`` section. Ctrl-C raises :class:`Interrupted` with the flights done."""
    p = _problem(problem)
    native, stopped = _ascent.montecarlo(p._native, samples, seed, threads)
    result = MonteCarlo(native, stopped)
    if stopped:
        raise Interrupted(f"Monte Carlo interrupted after {result.flown} flights", result)
    return result


class Optimum:
    """An optimisation's outcome: ``status`` and ``reason``, the ``design``, the optimised
    ``problem`` and its ``flight``, and the files of ``ascent optimise``."""

    def __init__(self, native: "_ascent.Optimum", interrupted: bool) -> None:
        self._native = native
        self.interrupted = interrupted
        self.record: Dict[str, Any] = json.loads(native.optimum_json())
        if interrupted:
            # Stopped during the verification, the record may still read as verified.
            self.record["verified"] = False
        self._flight: Optional[Flight] = None

    @property
    def status(self) -> str:
        """``converged`` only when the optimality conditions hold (and any verification passed);
        otherwise the test that stopped the run (``optimum.json``'s ``status``)."""
        return self.record["status"]

    @property
    def reason(self) -> str:
        """Why the run ended, in words."""
        return self.record["reason"]

    @property
    def success(self) -> bool:
        """Converged and verified (the command line's exit code 0); never after Ctrl-C."""
        return self._native.success and not self.interrupted

    @property
    def design(self) -> Dict[str, float]:
        """The design variables at the optimum, by JSON path."""
        return dict(self.record["design"])

    @property
    def objective(self) -> float:
        """The objective's value at the optimum."""
        return self.record["objective"]["value"]

    @functools.cached_property
    def history(self) -> Table:
        """One row per SQP iterate (``history.csv``)."""
        return _csv_table(self._native.history_csv())

    @property
    def problem(self) -> Problem:
        """The problem with the optimum applied (``problem_optimised.json``)."""
        return Problem(self._native.problem())

    @property
    def flight(self) -> Flight:
        """The optimum's flight."""
        if self._flight is None:
            self._flight = Flight(self._native.flight())
        return self._flight

    def to_files(self, folder: PathLike) -> List[Path]:
        """Write what ``ascent optimise`` writes into ``folder``; the paths written."""
        return [Path(folder) / n for n in self._native.to_files(os.fspath(folder))]

    def __repr__(self) -> str:
        return f"Optimum({self.status}: objective {self.objective!r})"


def optimise(
    problem: Union[PathLike, Mapping[str, Any], Problem],
    threads: Optional[int] = None,
    method: Optional[str] = None,
    seed: Optional[int] = None,
    max_evaluations: Optional[int] = None,
) -> Optimum:
    """Optimise a problem's design as ``ascent optimise`` does (``method`` ``"auto"``, ``"sqp"`` or
    ``"swarm"``; each argument overrides the problem's ``optimise`` section). Ctrl-C raises
    :class:`Interrupted` with the best point found."""
    p = _problem(problem)
    native, stopped = _ascent.optimise(p._native, threads, method, seed, max_evaluations)
    result = Optimum(native, stopped)
    if stopped:
        raise Interrupted("optimisation interrupted; result holds the best point", result)
    return result


class Pareto:
    """A sweep of one input with the rest re-optimised at each point: ``points``
    (``pareto.csv``), each point's ``optima`` record, and the files of ``ascent pareto``."""

    def __init__(self, native: "_ascent.Pareto", interrupted: bool) -> None:
        self._native = native
        self.interrupted = interrupted

    @functools.cached_property
    def points(self) -> Table:
        """One row per point (``pareto.csv``): the objective and design only where it verified."""
        return _csv_table(self._native.points_csv())

    @property
    def optima(self) -> List[Dict[str, Any]]:
        """Each point's optimiser record, as ``optimum.json`` has it."""
        return json.loads(self._native.optima_json())

    def to_files(self, folder: PathLike) -> List[Path]:
        """Write what ``ascent pareto`` writes into ``folder``; the paths written."""
        return [Path(folder) / n for n in self._native.to_files(os.fspath(folder))]


def pareto(
    problem: Union[PathLike, Mapping[str, Any], Problem],
    sweep: Optional[str] = None,
    threads: Optional[int] = None,
    independent: bool = False,
) -> Pareto:
    """Sweep one input as ``ascent pareto`` does: ``sweep`` is ``"PATH=FROM:TO:COUNT"`` (default:
    the problem's ``pareto`` section); with ``independent`` every point is optimised from the
    file's own start. Ctrl-C raises :class:`Interrupted` with the points done."""
    p = _problem(problem)
    native, stopped = _ascent.pareto(p._native, sweep, threads, independent)
    result = Pareto(native, stopped)
    if stopped:
        raise Interrupted("sweep interrupted; result holds the points done", result)
    return result
