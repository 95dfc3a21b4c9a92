"""The sweep folder: what is on disk, what is finished, and ``study.nc``.

Layout of ``DIR``::

    DIR/study.json              the study's identity, axes and points (written first)
    DIR/points/p0000/result.json  a finished point: status, parameters, results or error
    DIR/points/p0000/results.nc   its run's dataset (runners that make one)
    DIR/study.nc                the study dataset (rewritten at the end of every sweep)
    DIR/*.png                   the study's figures

A point is finished when its ``result.json`` exists; it is written atomically after the
point's ``results.nc``, so a crash or Ctrl-C at any instant leaves every finished point whole
and any other point absent (it is run again on ``--resume``). Points recorded as errors are run
again on ``--resume`` too (an error may come from the environment, e.g. memory).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from papilio.errors import ConfigError
from papilio.files import atomic_write_text, refuse_file_as_folder
from papilio.studies.outcome import PointOutcome
from papilio.studies.spec import Point, Study, units_of

STUDY_JSON = "study.json"
STUDY_NC = "study.nc"
RESULT_JSON = "result.json"
POINT_RESULTS = "results.nc"


def _jsonable(x: Any) -> Any:
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, np.generic):
        return _jsonable(x.item())
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_jsonable(v) for v in x]
    return x


def point_folder(out: Path, point: Point) -> Path:
    """``DIR/points/pNNNN``.

    Parameters
    ----------
    out
        The sweep folder.
    point
        The point.

    Returns
    -------
    Path
        Its folder.
    """
    return out / "points" / point.folder_name


def prepare(study: Study, out: Path, resume: bool) -> None:
    """Create ``DIR`` for the study or check that it holds the same study (``resume``).

    Parameters
    ----------
    study
        The study.
    out
        The sweep folder ``DIR``.
    resume
        Continue the sweep already there.

    Raises
    ------
    papilio.errors.ConfigError
        ``DIR`` exists and is not empty without ``resume``; or it holds another study, or no
        study, with ``resume``.
    """
    meta = out / STUDY_JSON
    refuse_file_as_folder(out)
    if resume:
        if not meta.exists():
            if out.exists() and any(out.iterdir()):
                raise ConfigError(f"--resume: {str(out)!r} holds no sweep ({STUDY_JSON} "
                                  "missing); choose an empty or new folder")
        else:
            saved = json.loads(meta.read_text())
            if saved.get("identity") != study.identity():
                raise ConfigError(
                    f"--resume: {str(out)!r} holds the sweep of another study "
                    f"({saved.get('name')!r}, identity {saved.get('identity')}); the study "
                    "file or its base changed since. Use a new --out folder")
            return
    elif out.exists() and any(out.iterdir()):
        raise ConfigError(f"--out {str(out)!r}: folder exists and is not empty; use --resume "
                          "to continue its sweep or choose a new folder")
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(meta, json.dumps(_jsonable({
        "name": study.name, "identity": study.identity(), "source": study.source,
        "base": str(study.base_path), "runner": study.runner, "grid": study.grid,
        "axes": [{"key": a.key, "name": a.name, "values": list(a.values), "units": a.units}
                 for a in study.axes],
        "points": [{"index": p.index, "label": p.label, "parameters": p.parameters,
                    "changes": p.changes} for p in study.points],
    }), indent=1) + "\n")


def finished(study: Study, out: Path) -> dict[int, dict[str, Any]]:
    """The points finished ``ok`` in ``DIR``.

    Parameters
    ----------
    study
        The study.
    out
        The sweep folder.

    Returns
    -------
    dict
        Index -> saved record.
    """
    done = {}
    for p in study.points:
        f = point_folder(out, p) / RESULT_JSON
        if f.exists():
            rec = json.loads(f.read_text())
            if rec.get("status") == "ok":
                done[p.index] = rec
    return done


def save_outcome(study: Study, out: Path, outcome: PointOutcome) -> dict[str, Any]:
    """Write a finished point (``results.nc`` first, then ``result.json``).

    Parameters
    ----------
    study
        The study.
    out
        The sweep folder.
    outcome
        The point's outcome.

    Returns
    -------
    dict
        The record written to ``result.json``.
    """
    from papilio.simulate.results import write_dataset

    point = study.points[outcome.index]
    folder = point_folder(out, point)
    folder.mkdir(parents=True, exist_ok=True)
    files = []
    if outcome.dataset is not None:
        write_dataset(outcome.dataset, folder / POINT_RESULTS)
        files.append(str(folder / POINT_RESULTS))
    rec = _jsonable({
        "index": point.index, "label": point.label, "parameters": point.parameters,
        "status": outcome.status, "wall_s": outcome.wall_s, "results": outcome.results,
        "error": outcome.error, "traceback": outcome.traceback, "files": files,
    })
    atomic_write_text(folder / RESULT_JSON, json.dumps(rec, indent=1) + "\n")
    return rec


def load_records(study: Study, out: Path) -> list[dict[str, Any] | None]:
    """Every point's saved record in study order.

    Parameters
    ----------
    study
        The study.
    out
        The sweep folder.

    Returns
    -------
    list
        One record per point (None: not run).
    """
    recs: list[dict[str, Any] | None] = []
    for p in study.points:
        f = point_folder(out, p) / RESULT_JSON
        recs.append(json.loads(f.read_text()) if f.exists() else None)
    return recs


def _is_number(x: Any) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) or x is None


def build_study_dataset(study: Study, records: list[dict[str, Any] | None]) -> xr.Dataset:
    """The study dataset.

    One dimension per axis (grid ``full``) or ``point``; every scalar result a variable (units
    from the key's suffix), lists of numbers with an extra dimension ``<name>_index``; the study's
    summaries (per-point values as variables, single values as attributes); lists of texts
    (the run's ``intersections`` warnings) as one ``"; "``-separated text; ``status`` and
    ``error`` per point. A failed point's results are NaN, except what its run produced before a
    divergence (``status`` says it failed).

    Parameters
    ----------
    study
        The study.
    records
        :func:`load_records`.

    Returns
    -------
    xarray.Dataset
        The contents of ``study.nc``.
    """
    if study.grid == "full":
        dims = tuple(a.name for a in study.axes)
        shape = study.shape
        coords: dict[str, Any] = {
            a.name: xr.Variable(a.name, np.asarray(a.values), {"units": a.units, "key": a.key})
            for a in study.axes}
    else:
        dims, shape = ("point",), (len(study.points),)
        coords = {"point": np.arange(len(study.points)),
                  "label": ("point", np.array([p.label for p in study.points], dtype=object))}
        for a in study.axes:
            vals = [p.parameters.get(a.name, math.nan) for p in study.points]
            if all(_is_number(x) for x in vals):
                arr = np.array([math.nan if x is None else x for x in vals], dtype=float)
            else:
                arr = np.array([str(x) for x in vals], dtype=object)
            coords[a.name] = xr.Variable("point", arr, {"units": a.units, "key": a.key})
    n = len(study.points)
    # gather every result key over the points (first occurrence decides the kind)
    kinds: dict[str, str] = {}
    lengths: dict[str, int] = {}
    for rec in records:
        if not rec:
            continue
        for k, x in rec.get("results", {}).items():
            if isinstance(x, list):
                # an empty list says nothing of its kind (e.g. no intersection warnings)
                if x and all(_is_number(e) for e in x):
                    kinds.setdefault(k, "list")
                    lengths[k] = max(lengths.get(k, 0), len(x))
                elif x and all(isinstance(e, str) for e in x):
                    kinds.setdefault(k, "text_list")
            elif isinstance(x, bool):
                kinds.setdefault(k, "bool")
            elif _is_number(x):
                kinds.setdefault(k, "number")
            elif isinstance(x, str):
                kinds.setdefault(k, "str")
    data: dict[str, Any] = {}
    status = np.array(["not_run"] * n, dtype=object)
    error = np.array([""] * n, dtype=object)
    wall = np.full(n, np.nan)
    for i, rec in enumerate(records):
        if rec:
            status[i] = rec["status"]
            error[i] = rec.get("error", "")
            wall[i] = rec.get("wall_s", math.nan)
    for k, kind in kinds.items():
        attrs = {"units": units_of(k)}
        if kind == "list":
            m = lengths[k]
            arr = np.full((n, m), np.nan)
            for i, rec in enumerate(records):
                x = rec.get("results", {}).get(k) if rec else None
                if isinstance(x, list) and all(_is_number(e) for e in x):
                    vals = [math.nan if e is None else e for e in x]
                    arr[i, : len(vals)] = vals
            data[k] = ((*dims, f"{k}_index"), arr.reshape(*shape, m), attrs)
        elif kind == "text_list":  # e.g. warnings: one text per point, "; "-separated
            arr = np.array([""] * n, dtype=object)
            for i, rec in enumerate(records):
                x = rec.get("results", {}).get(k) if rec else None
                if isinstance(x, list):
                    arr[i] = "; ".join(str(e) for e in x)
            data[k] = (dims, arr.reshape(shape), {})
        elif kind == "str":
            arr = np.array([""] * n, dtype=object)
            for i, rec in enumerate(records):
                if rec and isinstance(rec.get("results", {}).get(k), str):
                    arr[i] = rec["results"][k]
            data[k] = (dims, arr.reshape(shape), {})
        else:
            arr = np.full(n, np.nan)
            for i, rec in enumerate(records):
                x = rec.get("results", {}).get(k) if rec else None
                if _is_number(x) and x is not None or isinstance(x, bool):
                    arr[i] = float(x)
            data[k] = (dims, arr.reshape(shape), attrs)
    from papilio.studies.metrics import STUDY_SUMMARIES

    study_attrs: dict[str, float] = {}
    for name in study.summaries:
        for k, col in STUDY_SUMMARIES[name](study, records).items():
            if isinstance(col, list):  # one value per point
                data[k] = (dims, np.asarray(col, dtype=float).reshape(shape),
                           {"units": units_of(k), "summary": name})
            else:  # one value for the study
                study_attrs[k] = float(col)
    data["status"] = (dims, status.reshape(shape), {"description": "ok | error | not_run"})
    data["error"] = (dims, error.reshape(shape), {"description": "the point's error, if any"})
    data["point_wall_s"] = (dims, wall.reshape(shape), {"units": "s"})
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update({"study": study.name, "description": study.description,
                     "runner": study.runner, "grid": study.grid, "base": str(study.base_path),
                     "source": study.source, "identity": study.identity(),
                     "points_ok": int(np.sum(status == "ok")),
                     "points_error": int(np.sum(status == "error"))})
    ds.attrs.update(study_attrs)
    return ds


def write_study_dataset(ds: xr.Dataset, path: Path) -> None:
    """Write ``study.nc`` atomically (strings as variable-length text).

    Parameters
    ----------
    ds
        :func:`build_study_dataset`.
    path
        The file.
    """
    from papilio.simulate.results import write_dataset

    out = ds.copy()
    for name, var in out.variables.items():
        if var.dtype == object:
            out[name] = var.astype(str)
    write_dataset(out, path)
