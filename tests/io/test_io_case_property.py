"""Property test of the case loader: malformed cases raise only ConfigError naming a key path."""

from __future__ import annotations

import copy
import math
import tomllib
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from papilio.cli import main
from papilio.errors import ConfigError
from papilio.io.case import case_from_mapping

CASES = Path(__file__).resolve().parents[2] / "cases"
BASES = {p.stem: tomllib.loads(p.read_text()) for p in sorted(CASES.glob("*.toml"))
         if "mode" in tomllib.loads(p.read_text())}  # run cases (not the flyer's file)
# sections a user may add that the case files leave out
BASES["yokoyama2013_tethered"]["output"] = {"record_every": 1, "checkpoint_every_flaps": 1,
                                            "vtk_every_steps": 5}
BASES["yokoyama2013_tethered"]["animal"]["morphology"] = {"thorax": {"mass_kg": 1.2e-4}}
BASES["yokoyama2013_tethered"]["animal"]["kinematics"] = {
    "beta": {"mean_deg": 18.0, "amplitudes_deg": [62.0], "phases_deg": [0.0], "order": 1}}


def _paths(obj: Any, prefix: tuple[str, ...] = ()) -> list[tuple[str, ...]]:
    out = []
    if isinstance(obj, dict):
        for k, v in obj.items():
            out.append((*prefix, k))
            out.extend(_paths(v, (*prefix, k)))
    return out


scalars = st.one_of(
    st.none(), st.booleans(), st.integers(-10**6, 10**6),
    st.floats(allow_nan=True, allow_infinity=True), st.sampled_from([0, -1, 1e300, -0.0, 1e-300]),
    st.text(max_size=8), st.sampled_from(["vlm", "free", "fixed", "deg", "free_flight"]),
)
garbage = st.recursive(
    scalars,
    lambda inner: st.one_of(st.lists(inner, max_size=4),
                            st.dictionaries(st.text(max_size=6), inner, max_size=3)),
    max_leaves=8,
)


def _parent(tree: dict, path: tuple[str, ...]) -> dict | None:
    node: Any = tree
    for k in path[:-1]:
        if not isinstance(node, dict) or k not in node:
            return None
        node = node[k]
    return node if isinstance(node, dict) else None


@st.composite
def malformed(draw: st.DrawFn) -> tuple[dict, list[str]]:
    """A case mapping with 1-3 mutations; returns it, the key names mutated and its file."""
    stem = draw(st.sampled_from(sorted(BASES)))
    data = copy.deepcopy(BASES[stem])
    names: list[str] = []
    for _ in range(draw(st.integers(1, 3))):
        paths = _paths(data)
        kind = draw(st.sampled_from(["replace", "delete", "unknown", "nest"]))
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = _parent(data, path)
        if parent is None:
            continue
        names.extend(path)
        if kind == "replace":
            parent[path[-1]] = draw(garbage)
        elif kind == "delete":
            parent.pop(path[-1], None)
        elif kind == "unknown":
            target = parent.get(path[-1])
            key = draw(st.text(min_size=1, max_size=6))
            names.append(key)
            (target if isinstance(target, dict) else parent)[key] = draw(garbage)
        else:  # nested garbage in place of a value
            parent[path[-1]] = {draw(st.text(max_size=5)): draw(garbage)}
    # the file it came from: paths in a case (saved states) are relative to it
    return data, names, str(CASES / f"{stem}.toml")


@settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(malformed())
def test_io_case_malformed_only_config_error(case: tuple[dict, list[str], str]) -> None:
    data, names, source = case
    try:
        case_from_mapping(data, source=source)
    except ConfigError as err:
        msg = str(err)
        assert msg and "\n" not in msg.strip()
        assert "np.float" not in msg and "np.int" not in msg, msg  # values, not numpy reprs
        # the message names a key path: one of the mutated keys or a section above them (the
        # mode and the animal decide which other keys apply, so they may be named too)
        known = set(names) | {"animal", "mode"}
        assert any(k and (k in msg or repr(k) in msg) for k in known), msg


@pytest.mark.parametrize(("table", "key", "value"), [
    ("output", "checkpoint_every_flaps", -1),
    ("output", "checkpoint_every_flaps", 1.5),
    ("output", "vtk_every_steps", -3),
    ("output", "vtk_every_steps", "5"),
])
def test_io_case_output_keys_validated(table: str, key: str, value: Any) -> None:
    data = copy.deepcopy(BASES["yokoyama2013_tethered"])
    data[table][key] = value
    with pytest.raises(ConfigError, match=f"{table}.{key}"):
        case_from_mapping(data)


def test_io_case_output_defaults() -> None:
    data = copy.deepcopy(BASES["yokoyama2013_tethered"])
    del data["output"]
    c = case_from_mapping(data)
    assert (c.checkpoint_every_flaps, c.vtk_every_steps, c.record_every) == (1, 5, 1)
    assert not math.isnan(c.period)


@pytest.mark.parametrize("text", [
    'mode = "tethered"\n[animal]\npreset = 3\n',
    'mode = "tethered"\n[animal]\npreset = "parantica_sita_a"\n[time]\nflaps = "x"\n',
    'mode = "tethered"\n[animal]\npreset = "parantica_sita_a"\n[aerodynamics.zzz]\na = 1\n',
    'this is not toml',
])
def test_io_case_cli_bad_case_exit_2_no_folder(tmp_path: Path, capsys, text: str) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    out = tmp_path / "never"
    assert main(["run", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("papilio: error:")
    assert not out.exists()
