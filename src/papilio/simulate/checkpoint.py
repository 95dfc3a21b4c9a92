"""Saved simulation states: checkpoints, resumed runs and perturbed restarts.

A :class:`SimulationState` holds everything needed to continue a run bit for bit:

* the step loop (:class:`papilio.simulate.loop.LoopState`): time, step count, ``q``, ``qd``,
  the partition in force (e.g. after a free-flight release), the divergence origin, the
  added-mass stabilization's velocity history / ``qdd*`` / ``M_a``, the current record and
  loads (held over the next step), the AB2 integrator's history and every record kept so far
  (the results up to then);
* the aerodynamics model's memory, its public ``state()`` (e.g. the
  :class:`papilio.aero.vlm.VortexLatticeState` of a vortex lattice: circulations, wakes,
  wake velocities, kinematics, the circulation history; the previous time and normal
  velocities of the quasi-steady model), put back with ``restore()``: this module knows no
  model's internals;
* the identity of the case (:func:`case_identity`: every validated key, floats exactly, and
  the papilio version), so that a resume with another case is refused naming the key that
  differs, and free ``meta`` values (wall time so far, the VTK writer's state).

File format (:meth:`SimulationState.save` / :meth:`SimulationState.load`): one ``.npz`` of
plain numpy arrays, no pickled objects (``numpy.load(..., allow_pickle=False)``): the array
``__header__`` is a JSON document (format name, version and the state as a tree whose arrays
are references ``{"__array__": "a17"}`` to the other entries; papilio dataclasses are tagged
with their class, :func:`_encode`). Written atomically (:func:`papilio.files.atomic_output`),
so a checkpoint is never half written; a damaged or foreign file is refused on one line.

Usage::

    sim = Simulation(case); sim.run()                  # or stop anywhere (hook, on_flap)
    st = sim.state(); st.save("out/x/checkpoint.npz")
    st = SimulationState.load("out/x/checkpoint.npz")
    sim2 = Simulation.from_state(case, st)              # ConfigError if the case differs
    sim2.run()                                          # same results as uninterrupted
    sim3 = Simulation.from_state(case, st.perturbed(delta_q=dq))   # stability analysis
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import importlib
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from papilio import __version__
from papilio.aero.interface import SurfaceLoads
from papilio.errors import ConfigError
from papilio.files import atomic_output
from papilio.simulate.config import Case, case_tree, flatten
from papilio.simulate.coupling import CoupledLoads
from papilio.simulate.loop import LoopState, StepRecord

FloatArray = NDArray[np.float64]

#: ``__header__["format"]`` of a checkpoint file.
FORMAT = "papilio-checkpoint"
#: Version of the file layout.
VERSION = 2
_RECORD_FIELDS = [f.name for f in dataclasses.fields(StepRecord)]


# ---------------------------------------------------------------------------- case identity
#: Case fields a resume may change: the number of flaps (a run may be continued for more) and
#: the labels (name, description, the file's path), which change no number.
RESUMABLE_CHANGES: tuple[str, ...] = ("time.flaps", "name", "description", "source")


#: Case fields a start state (``free_flight.initial_state``, ``steps=False`` of
#: :meth:`SimulationState.check_case`) may differ in besides those: where it is read from and
#: the perturbation added after it, the feedback law that acts from it on and the divergence
#: limits of the flight from it (they change where a flight stops, not its numbers).
START_CHANGES: tuple[str, ...] = ("free_flight.initial_state", "perturbation", "control",
                                  "free_flight.max_displacement", "free_flight.max_attitude")


def _is_field_default(case: Case, path: str) -> bool:
    """True if the case's value at a plain field path (``"aerodynamics.leading_edge"``) is
    that dataclass field's default (a key a newer papilio added, at its old behaviour)."""
    import dataclasses

    if "[" in path:
        return False
    *parents, name = path.split(".")
    obj: Any = case
    for part in parents:
        obj = getattr(obj, part, None)
        if obj is None:
            return False
    if not dataclasses.is_dataclass(obj):
        return False
    for f in dataclasses.fields(obj):
        if f.name == name:
            if f.default is not dataclasses.MISSING:
                return bool(getattr(obj, name) == f.default)
            if f.default_factory is not dataclasses.MISSING:
                return bool(getattr(obj, name) == f.default_factory())
    return False


def case_identity(case: Case) -> dict[str, Any]:
    """What a saved state must share with the case it is resumed with.

    Every field of the validated case (:func:`papilio.simulate.config.case_tree`; floats
    compared to round-off, :data:`FLOAT_KEY_RTOL`) except :data:`RESUMABLE_CHANGES`, and the
    papilio version that wrote it.

    Parameters
    ----------
    case : papilio.simulate.config.Case
        The validated case.

    Returns
    -------
    dict
        ``{"papilio_version": str, "sha256": digest of the canonical JSON of "keys",
        "keys": {key path: value}}`` (key paths are the case's field paths, e.g.
        ``"aerodynamics.wake_eddy_viscosity_factor"``, ``"butterfly.bodies[2].inertia"``).
    """
    keys = {k: v for k, v in flatten(case_tree(case)).items()
            if not any(k == x or k.startswith(x + ".") for x in RESUMABLE_CHANGES)}
    text = json.dumps(keys, sort_keys=True, separators=(",", ":"))
    return {"papilio_version": __version__,
            "sha256": hashlib.sha256(text.encode()).hexdigest(), "keys": keys}


#: Relative tolerance of a float key in :meth:`SimulationState.check_case`, relative to the
#: largest magnitude in that key's value. Derived keys (a preset's planform coefficients, a
#: body's inertia) are computed at load, and another NumPy or CPU rounds them differently in
#: the last digits (up to ~3e-13 relative measured between two installs); a number typed into a
#: case file is never changed that little on purpose.
FLOAT_KEY_RTOL = 1e-10


def _numbers(value: Any) -> list[float] | None:
    """The value's numbers in order if it is a number or a (nested) list of numbers."""
    if isinstance(value, bool):
        return None
    if isinstance(value, int | float):
        return [float(value)]
    if isinstance(value, list):
        out: list[float] = []
        for v in value:
            n = _numbers(v)
            if n is None:
                return None
            out.extend(n)
        return out
    return None


def _nesting(value: Any) -> Any:
    """The list structure of a value (its numbers replaced by None)."""
    return [_nesting(v) for v in value] if isinstance(value, list) else None


def same_key_value(old: Any, new: Any) -> bool:
    """Whether a saved case key's value and the case's agree (floats to round-off).

    Parameters
    ----------
    old, new
        JSON values of one key path (:func:`case_identity`).

    Returns
    -------
    bool
        True if equal, or both numbers / lists of numbers of one shape whose differences are
        within :data:`FLOAT_KEY_RTOL` of the value's largest magnitude.
    """
    if old == new:
        return True
    a, b = _numbers(old), _numbers(new)
    if a is None or b is None or _nesting(old) != _nesting(new):
        return False
    scale = max(max(map(abs, a), default=0.0), max(map(abs, b), default=0.0))
    return all(abs(x - y) <= FLOAT_KEY_RTOL * scale for x, y in zip(a, b, strict=True))


def _short(value: Any) -> str:
    text = json.dumps(value)
    return text if len(text) <= 60 else text[:57] + "..."


# ---------------------------------------------------------------------------- the state
@dataclass
class SimulationState:
    """Everything needed to continue a :class:`papilio.simulate.Simulation` bit for bit.

    Attributes
    ----------
    loop
        The step loop's state (time, ``q``, ``qd``, partition, integrator memory, records).
    aero
        The aerodynamics model's memory, its ``state()`` (e.g. a
        :class:`papilio.aero.vlm.VortexLatticeState`).
    aero_model
        The model's class name (a resume builds the same model).
    case
        :func:`case_identity` of the case it was saved from.
    meta
        Free JSON-able values: ``wall_s`` (wall time [s] of the run so far), ``case_name``,
        and whatever the caller added (e.g. ``vtk``: the VTK writer's state).
    """

    loop: LoopState
    aero: Any
    aero_model: str
    case: dict[str, Any]
    meta: dict[str, Any] = field(default_factory=dict)

    # -- convenience
    @property
    def time(self) -> float:
        """Simulation time [s] of the state."""
        return self.loop.t

    @property
    def n_steps(self) -> int:
        """Steps taken since the start."""
        return self.loop.n_steps

    @property
    def q(self) -> FloatArray:
        """(15,) coordinates (order of :data:`papilio.dynamics.COORDINATE_NAMES`)."""
        return self.loop.q

    @property
    def qd(self) -> FloatArray:
        """(15,) rates."""
        return self.loop.qd

    def check_case(self, case: Case, aero: Any | None = None, steps: bool = True) -> None:
        """Refuse a case that differs from the saved one (in anything but
        :data:`RESUMABLE_CHANGES`) or a checkpoint written by another papilio version.

        Parameters
        ----------
        case
            The case of the resumed run.
        aero
            The aerodynamics model it builds (its class must be the saved one).
        steps
            Also refuse a state already past the case's last step (False: a state the run
            starts from, ``free_flight.initial_state``, whose steps count as lead-in).

        Raises
        ------
        papilio.errors.ConfigError
            Naming every differing key path with its saved and its new value.
        """
        now = case_identity(case)
        parts = []
        if self.case.get("papilio_version") != now["papilio_version"]:
            parts.append(f"papilio version {self.case.get('papilio_version')} wrote the "
                         f"checkpoint, this is {now['papilio_version']}")
        old, new = self.case.get("keys", {}), now["keys"]
        if not steps:  # a start state: the case's perturbation is applied after it
            old, new = ({k: v for k, v in d.items() if not k.startswith(START_CHANGES)}
                        for d in (old, new))
        for k in sorted(set(old) | set(new)):
            if k not in new:
                parts.append(f"{k} = {_short(old[k])} in the checkpoint, not in the case")
            elif k not in old:
                # a key added to papilio after the checkpoint was written: the same physics
                # if the case keeps that key's default
                if not _is_field_default(case, k):
                    parts.append(f"{k} = {_short(new[k])} in the case, not in the checkpoint")
            elif not same_key_value(old[k], new[k]):
                parts.append(f"{k} = {_short(old[k])} in the checkpoint, {_short(new[k])} in "
                             "the case")
        if aero is not None and type(aero).__name__ != self.aero_model:
            parts.append(f"aerodynamics model {self.aero_model} in the checkpoint, "
                         f"{type(aero).__name__} in the case")
        if parts:
            more = f" (and {len(parts) - 4} more)" if len(parts) > 4 else ""
            raise ConfigError("resume: the checkpoint was saved for another case: "
                              + "; ".join(parts[:4]) + more)
        if not steps:
            return
        spf = case.time.steps_per_flap
        lead = case.free_flight.prescribed_flaps if case.mode == "free_flight" else 0
        if self.loop.n_steps > (lead + case.time.flaps) * spf:
            raise ConfigError(f"time.flaps = {case.time.flaps}: the checkpoint is already at "
                              f"step {self.loop.n_steps} (flap {self.loop.n_steps / spf - lead:g}"
                              ")")

    def perturbed(self, delta_q: ArrayLike | None = None, delta_qd: ArrayLike | None = None
                  ) -> SimulationState:
        """A copy with ``q + delta_q`` and ``qd + delta_qd`` at the same instant.

        For stability analyses: restart perturbed runs with ``Simulation.from_state``. The
        aerodynamic loads of this instant are held (computed at the unperturbed state: the
        perturbation acts on the loads from the next step on, as if applied just after the
        load evaluation of the explicit coupling); the accelerations and control forces are
        re-solved at the perturbed state when it is restored.

        Parameters
        ----------
        delta_q, delta_qd
            (15,) changes of the coordinates [m, rad] and rates [m/s, rad/s]; only the free
            coordinates of the current partition may change (the prescribed ones are reset to
            their motion every step).

        Returns
        -------
        SimulationState
            The perturbed copy.

        Raises
        ------
        ValueError
            A wrong shape or a nonzero change of a prescribed coordinate.
        """
        n = self.loop.q.size
        dq = np.zeros(n) if delta_q is None else np.asarray(delta_q, dtype=float)
        dqd = np.zeros(n) if delta_qd is None else np.asarray(delta_qd, dtype=float)
        if dq.shape != (n,) or dqd.shape != (n,):
            raise ValueError(f"delta_q, delta_qd: must have shape ({n},), got {dq.shape}, "
                             f"{dqd.shape}")
        prescribed = [i for i in range(n) if i not in set(self.loop.free)]
        bad = [i for i in prescribed if dq[i] != 0.0 or dqd[i] != 0.0]
        if bad:
            raise ValueError(f"delta_q/delta_qd: coordinates {bad} are prescribed (free: "
                             f"{list(self.loop.free)}); only free coordinates can be perturbed")
        out = copy.deepcopy(self)
        lp = out.loop
        lp.q = lp.q + dq
        lp.qd = lp.qd + dqd
        # the added-mass stabilization's velocity history keeps the unperturbed qd at t: the
        # lattice's circulation of t was computed with it, so on the next step its rate and
        # the stabilization's qdd* see the same velocity jump and cancel (replacing the entry
        # made qdd* ~ dqd / dt at t against held loads without it: a spurious impulse)
        lp.stale = True
        out.meta["perturbed"] = True
        return out

    # -- files
    def to_tree(self) -> dict[str, Any]:
        """Plain-data form (dicts, lists, numbers, strings, arrays).

        Returns
        -------
        dict
            The state as plain data.
        """
        lp = self.loop
        recs = lp.records
        records = {name: np.array([getattr(r, name) for r in recs], dtype=float)
                   for name in _RECORD_FIELDS} if recs else None
        return {
            "loop": {
                "t": lp.t, "n_steps": lp.n_steps, "q": lp.q, "qd": lp.qd,
                "free": list(lp.free), "origin": lp.origin,
                "qd_history": [{"t": t, "qd": v} for t, v in lp.qd_history],
                "qdd_ref": lp.qdd_ref, "added_mass": lp.added_mass,
                "current": _dataclass_tree(lp.current),
                "loads": {"tau": lp.loads.tau, "force": lp.loads.force,
                          "moment": lp.loads.moment, "body_force": lp.loads.body_force,
                          "surfaces": [_dataclass_tree(s) for s in lp.loads.surfaces]},
                "integrator": lp.integrator,
                "n_records": len(recs), "records": records, "stale": lp.stale,
            },
            "aero": self.aero, "aero_model": self.aero_model,
            "case": self.case,
            "meta": self.meta,
        }

    @classmethod
    def from_tree(cls, tree: dict[str, Any]) -> SimulationState:
        """Inverse of :meth:`to_tree`.

        Parameters
        ----------
        tree : dict
            Output of :meth:`to_tree`.

        Returns
        -------
        SimulationState
            The state.
        """
        lt = tree["loop"]
        n_rec = int(lt["n_records"])
        recs: list[StepRecord] = []
        if n_rec:
            cols = lt["records"]
            recs = [StepRecord(**{k: (float(cols[k][i]) if k == "t" else cols[k][i].copy())
                                  for k in _RECORD_FIELDS}) for i in range(n_rec)]
        cur = lt["current"]
        current = StepRecord(**{k: float(cur[k]) if k == "t" else cur[k]
                                for k in _RECORD_FIELDS})
        if recs and recs[-1].t == current.t and all(
                np.array_equal(getattr(recs[-1], k), getattr(current, k))
                for k in _RECORD_FIELDS):
            current = recs[-1]
        ld = lt["loads"]
        loads = CoupledLoads(surfaces=[SurfaceLoads(**s) for s in ld["surfaces"]],
                             tau=ld["tau"], force=ld["force"], moment=ld["moment"],
                             body_force=ld["body_force"])
        loop = LoopState(
            t=float(lt["t"]), n_steps=int(lt["n_steps"]), q=lt["q"], qd=lt["qd"],
            free=tuple(int(i) for i in lt["free"]), origin=lt["origin"],
            qd_history=[(float(h["t"]), h["qd"]) for h in lt["qd_history"]],
            qdd_ref=lt["qdd_ref"], added_mass=lt["added_mass"], current=current, loads=loads,
            integrator=lt["integrator"],
            records=recs, stale=bool(lt["stale"]),
        )
        return cls(loop=loop, aero=tree["aero"], aero_model=str(tree["aero_model"]),
                   case=dict(tree["case"]), meta=dict(tree["meta"]))

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the state to an ``.npz`` (arrays + JSON header), atomically.

        Parameters
        ----------
        path : str or os.PathLike
            Destination (``.npz``).

        Returns
        -------
        Path
            The file written.
        """
        arrays: dict[str, np.ndarray] = {}
        state = _encode(self.to_tree(), arrays)
        header = {"format": FORMAT, "version": VERSION, "sha256": _digest(arrays),
                  "state": state}
        arrays["__header__"] = np.array(json.dumps(header))
        p = Path(path)
        with atomic_output(p) as tmp, open(tmp, "wb") as fh:
            np.savez(fh, **arrays)
        return p

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> SimulationState:
        """Read a state written by :meth:`save`.

        Parameters
        ----------
        path : str or os.PathLike
            The ``.npz`` file.

        Returns
        -------
        SimulationState
            The state.

        Raises
        ------
        papilio.errors.ConfigError
            A missing, unreadable or foreign file.
        """
        p = Path(path)
        try:
            with np.load(p, allow_pickle=False) as data:
                arrays = {k: data[k] for k in data.files}
        except OSError as err:
            if not p.exists() or p.is_dir():
                raise ConfigError(f"checkpoint {str(p)!r}: cannot be read "
                                  f"({err.strerror or 'not a file'})") from None
            raise ConfigError(f"checkpoint {str(p)!r}: damaged or not a papilio checkpoint "
                              "(not a readable .npz archive)") from None
        except Exception:  # noqa: BLE001 - zip/zlib/numpy errors of a damaged file
            raise ConfigError(f"checkpoint {str(p)!r}: damaged or not a papilio checkpoint "
                              "(not a readable .npz archive)") from None
        try:
            header = json.loads(str(arrays.pop("__header__")))
            fmt, version = header.get("format"), header.get("version")
        except (KeyError, ValueError, AttributeError):
            raise ConfigError(f"checkpoint {str(p)!r}: not a papilio checkpoint") from None
        if fmt != FORMAT or version != VERSION:
            raise ConfigError(f"checkpoint {str(p)!r}: format {fmt!r} version {version!r}; "
                              f"this papilio reads {FORMAT!r} version {VERSION} (rerun without "
                              "--resume)")
        if header.get("sha256") != _digest(arrays):
            raise ConfigError(f"checkpoint {str(p)!r}: damaged (its arrays do not match the "
                              "checksum written with them)")
        try:
            return cls.from_tree(_decode(header["state"], arrays))
        except Exception:  # noqa: BLE001 - a header that does not describe a state
            raise ConfigError(f"checkpoint {str(p)!r}: damaged (its contents do not describe "
                              "a saved state)") from None


# ---------------------------------------------------------------------------- helpers
def _dataclass_tree(obj: Any) -> dict[str, Any]:
    return {f.name: getattr(obj, f.name) for f in dataclasses.fields(obj)}


def _digest(arrays: dict[str, np.ndarray]) -> str:
    """SHA-256 of the arrays (names, dtypes, shapes, bytes): a damaged file is detected even
    where the zip format's own check is not applied."""
    h = hashlib.sha256()
    for key in sorted(arrays):
        a = np.ascontiguousarray(arrays[key])
        h.update(f"{key}:{a.dtype.str}:{a.shape};".encode())
        h.update(a.tobytes())
    return h.hexdigest()


_TAGS = ("__array__", "__dataclass__", "__tuple__")


def _encode(obj: Any, arrays: dict[str, np.ndarray]) -> Any:
    """JSON-able form of a state tree; its arrays go to ``arrays`` as ``{"__array__": key}``.

    Dataclasses of papilio (e.g. the models' states) become ``{"__dataclass__":
    "module:Class", "fields": {...}}`` and tuples ``{"__tuple__": [...]}``, so that
    :func:`_decode` rebuilds the same objects: a model's ``state()`` needs no code here.
    """
    if isinstance(obj, np.ndarray):
        key = f"a{len(arrays)}"
        if obj.dtype == object:
            raise TypeError("checkpoint: object arrays cannot be saved")
        arrays[key] = np.ascontiguousarray(obj)
        return {"__array__": key}
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        cls = type(obj)
        if not cls.__module__.startswith("papilio."):
            raise TypeError(f"checkpoint: cannot save a {cls.__name__} (not a papilio class)")
        return {"__dataclass__": f"{cls.__module__}:{cls.__qualname__}",
                "fields": _encode(_dataclass_tree(obj), arrays)}
    if isinstance(obj, dict):
        if any(k in _TAGS for k in obj):
            raise TypeError(f"checkpoint: the keys {_TAGS} are reserved")
        return {str(k): _encode(v, arrays) for k, v in obj.items()}
    if isinstance(obj, tuple):
        return {"__tuple__": [_encode(v, arrays) for v in obj]}
    if isinstance(obj, list):
        return [_encode(v, arrays) for v in obj]
    if isinstance(obj, np.floating | np.integer | np.bool_):
        return obj.item()
    if obj is None or isinstance(obj, bool | int | float | str):
        return obj
    raise TypeError(f"checkpoint: cannot save a {type(obj).__name__}")


def _decode(obj: Any, arrays: dict[str, np.ndarray]) -> Any:
    """Inverse of :func:`_encode` (only papilio dataclasses are rebuilt)."""
    if isinstance(obj, dict):
        if set(obj) == {"__array__"}:
            return np.array(arrays[obj["__array__"]])
        if set(obj) == {"__tuple__"}:
            return tuple(_decode(v, arrays) for v in obj["__tuple__"])
        if set(obj) == {"__dataclass__", "fields"}:
            module, _, name = str(obj["__dataclass__"]).partition(":")
            if not module.startswith("papilio."):
                raise ValueError(f"checkpoint: class {obj['__dataclass__']!r} is not papilio's")
            cls: Any = importlib.import_module(module)
            for part in name.split("."):
                cls = getattr(cls, part)
            if not dataclasses.is_dataclass(cls):
                raise ValueError(f"checkpoint: {obj['__dataclass__']!r} is not a dataclass")
            return cls(**_decode(obj["fields"], arrays))
        return {k: _decode(v, arrays) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_decode(v, arrays) for v in obj]
    return obj
