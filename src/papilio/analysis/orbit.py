"""A periodic orbit on disk: its saved start state, the trimmed case, the trim record.

A folder written by :meth:`PeriodicOrbit.save` (``papilio trim CASE --out DIR``) holds

* ``orbit.npz``: the :class:`papilio.simulate.SimulationState` the orbit starts from (the
  base state of the final period map, wake included, with the orbit's body state and
  parameters; see :mod:`papilio.analysis.periodic`);
* ``trimmed.toml``: the case with the trimmed joint kinematics and
  ``free_flight.initial_state = "orbit.npz"``: ``papilio run DIR/trimmed.toml`` flies the
  orbit (its first period is the orbit's period, bit for bit);
* ``trim.json``: ``residual_norm``, ``iterations``, ``parameters`` {name: value [rad]},
  ``initial_state`` {name: value}, ``cost_J``, ``energy_loss_J`` and the search's record
  (``residual``, ``history``, ``flights``, ``wall_s``, ``workers``, ``command``...).

:meth:`PeriodicOrbit.load` reads such a folder (or a trimmed case file, e.g. the shipped
``cases/yokoyama2013_periodic.toml``, whose state sits beside it).
"""

from __future__ import annotations

import json
import os
import tomllib
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import tomli_w
from numpy.typing import NDArray

from papilio.analysis.periodic import PeriodMap, body_state, state_names_for
from papilio.errors import ConfigError
from papilio.files import atomic_write_text
from papilio.simulate.checkpoint import SimulationState

if TYPE_CHECKING:
    from papilio.analysis.trim import TrimResult
    from papilio.io.case import Case

FloatArray = NDArray[np.float64]

#: File names inside an orbit folder.
STATE_FILE = "orbit.npz"
CASE_FILE = "trimmed.toml"
RECORD_FILE = "trim.json"


@dataclass
class PeriodicOrbit:
    """A periodic orbit of a free flight: its case, start state and trim record.

    Attributes
    ----------
    case
        The trimmed case (kinematics with the orbit's parameters).
    state
        The saved state the orbit starts from (wake included).
    parameter_names
        The parameters the search adjusted.
    record
        The trim record (``trim.json`` contents; empty if unknown).
    """

    case: Case
    state: SimulationState
    parameter_names: tuple[str, ...]
    record: dict[str, Any] = field(default_factory=dict)

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the body state."""
        return state_names_for(self.case)

    @property
    def x0(self) -> FloatArray:
        """The orbit's initial body state."""
        return body_state(self.state.q, self.state.qd, self.state_names)

    @property
    def p0(self) -> FloatArray:
        """The orbit's parameter values [rad]."""
        return self.period_map().p0

    @property
    def period(self) -> float:
        """``T`` [s]."""
        return self.case.period

    def period_map(self, parameters: Sequence[str] | None = None) -> PeriodMap:
        """The once-per-period map about the orbit (default: the trimmed parameters).

        Parameters
        ----------
        parameters : sequence of str, optional
            Fourier parameters of the map (default: the trimmed ones).

        Returns
        -------
        papilio.analysis.periodic.PeriodMap
            The map.
        """
        names = self.parameter_names if parameters is None else tuple(parameters)
        return PeriodMap(self.case, self.state, names)

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_trim(cls, result: TrimResult, record: dict[str, Any] | None = None
                  ) -> PeriodicOrbit:
        """The orbit a :func:`papilio.analysis.trim.find_periodic_orbit` result found.

        Parameters
        ----------
        result : papilio.analysis.trim.TrimResult
            The search's result.
        record : dict, optional
            Extra metadata kept with the orbit.

        Returns
        -------
        PeriodicOrbit
            The orbit.
        """
        pm = result.pmap
        case = replace(pm.case_for(result.p0), record_every=pm._record_every)  # noqa: SLF001
        state = pm.state_at(result.x0, result.p0)
        rec = {
            "residual_norm": result.residual_norm,
            "iterations": result.iterations,
            "parameters": dict(zip(pm.parameter_names, map(float, result.p0), strict=True)),
            "initial_state": dict(zip(pm.state_names, map(float, result.x0), strict=True)),
            "cost_J": result.cost_J,
            "energy_loss_J": result.energy_loss,
            "converged": result.converged,
            "residual": dict(zip(pm.state_names, map(float, result.residual), strict=True)),
            "state_scales": dict(zip(pm.state_names, map(float, pm.scales), strict=True)),
            "flights": result.flights,
            "rejected_crossing": result.rejected,
            "wall_s": result.wall_s,
            "flights_cpu_s": result.flights_cpu_s,
            "period_s": pm.period,
            "history": result.history,
        }
        rec.update(record or {})
        state.meta["trim"] = {k: v for k, v in _plain(rec).items() if k != "history"}
        return cls(case=case, state=state, parameter_names=pm.parameter_names, record=rec)

    # ------------------------------------------------------------------ files
    def save(self, folder: str | os.PathLike[str], source: str | os.PathLike[str] | None = None,
             name: str | None = None) -> dict[str, Path]:
        """Write ``orbit.npz``, ``trimmed.toml`` and ``trim.json`` into ``folder``.

        Parameters
        ----------
        folder
            Output folder (created).
        source
            The case file the trim started from (its TOML is the template of the trimmed
            case; default ``case.source``).
        name
            ``name`` of the trimmed case (default: the source's name + ``"_periodic"``).

        Returns
        -------
        dict
            ``{"state": ..., "case": ..., "record": ...}`` paths.
        """
        out = Path(folder)
        out.mkdir(parents=True, exist_ok=True)
        state_path = self.state.save(out / STATE_FILE)
        case_path = write_trimmed_case(self.case, out / CASE_FILE, STATE_FILE,
                                       source or self.case.source, name)
        rec_path = out / RECORD_FILE
        atomic_write_text(rec_path, json.dumps(_plain(self.record), indent=2) + "\n")
        return {"state": state_path, "case": case_path, "record": rec_path}

    @classmethod
    def load(cls, where: str | os.PathLike[str]) -> PeriodicOrbit:
        """Read an orbit folder or a trimmed case file.

        Parameters
        ----------
        where : str or os.PathLike
            An orbit folder or a trimmed case file.

        Returns
        -------
        PeriodicOrbit
            The orbit.

        Raises
        ------
        papilio.errors.ConfigError
            Not an orbit (no trimmed case or no ``free_flight.initial_state``).
        """
        from papilio.io.case import load_case

        p = Path(where)
        case_path = p / CASE_FILE if p.is_dir() else p
        if not case_path.is_file():
            raise ConfigError(f"{str(p)!r}: not a periodic orbit (no {CASE_FILE} in the folder"
                              " and not a case file)")
        case = load_case(case_path)
        if case.mode != "free_flight" or case.free_flight.initial_state is None:
            raise ConfigError(f"{str(case_path)!r}: not a periodic orbit (a free-flight case "
                              "with free_flight.initial_state, written by papilio trim)")
        state = SimulationState.load(case.free_flight.initial_state)
        state.check_case(case, steps=False)
        record: dict[str, Any] = {}
        rec_path = case_path.parent / RECORD_FILE if p.is_dir() else None
        meta_rec = state.meta.get("trim")
        if rec_path is not None and rec_path.is_file():
            record = json.loads(rec_path.read_text())
        elif isinstance(meta_rec, dict):
            record = dict(meta_rec)
        names = tuple(record.get("parameters", {}) or state.meta.get("trim_parameters", ()))
        return cls(case=case, state=state, parameter_names=names, record=record)


def write_trimmed_case(case: Case, path: Path, state_file: str, source: str | os.PathLike[str],
                       name: str | None = None, header: str = "") -> Path:
    """Write the trimmed case: the source TOML with the orbit's kinematics and start state.

    The source case file's tables are kept (comments are not); ``[animal.kinematics]``
    becomes the full trimmed kinematics (radians), ``free_flight.initial_state`` the state
    file (relative to the written case), ``time.steps_per_flap`` the trimmed case's,
    ``aerodynamics.wake`` the trimmed case's (a lattice), ``[wings]`` the trimmed case's
    feathering (``papilio trim --feathering``), ``[perturbation]`` is dropped
    (the orbit is unperturbed; add one to study a flight from it).

    Parameters
    ----------
    case : papilio.simulate.config.Case
        The trimmed case.
    path : pathlib.Path
        Destination (TOML).
    state_file : str
        The orbit's state file, relative to ``path``'s folder.
    source : str or os.PathLike
        The source case file whose tables are kept.
    name : str, optional
        The written case's name.
    header : str, optional
        Comment lines put first (e.g. the command that regenerates the file).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    data: dict[str, Any] = {}
    if source and Path(source).is_file():
        data = tomllib.loads(Path(source).read_text())
    stem = data.get("name", Path(source).stem if source else case.name)
    data["name"] = name or f"{stem}_periodic"
    data["description"] = (f"Periodic orbit of {stem} (papilio trim): the trimmed joint "
                           "kinematics, flown from the orbit's saved state (wake included)")
    animal = data.setdefault("animal", {})
    animal["kinematics"] = case.kinematics.to_mapping()
    ff = data.setdefault("free_flight", {})
    ff["initial_state"] = state_file
    # the saved state's time step (papilio trim --steps-per-flap may differ from the source's)
    data.setdefault("time", {})["steps_per_flap"] = int(case.time.steps_per_flap)
    if case.aerodynamics.model == "vlm":  # papilio trim --wake may have changed it
        data.setdefault("aerodynamics", {})["wake"] = case.aerodynamics.wake
    if case.wings.passive:  # papilio trim --feathering may have changed it
        data["wings"] = {"feathering": "passive",
                         "torsion_stiffness_Nm_rad": float(case.wings.torsion_stiffness),
                         "torsion_damping_ratio": float(case.wings.torsion_damping_ratio)}
    else:
        data.pop("wings", None)
    data.pop("perturbation", None)
    comments = "".join(f"# {line}\n" for line in header.splitlines())
    atomic_write_text(path, comments + tomli_w.dumps(data))
    return path


def _plain(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj


__all__ = ["CASE_FILE", "RECORD_FILE", "STATE_FILE", "PeriodicOrbit", "write_trimmed_case"]
