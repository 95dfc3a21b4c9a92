"""Each numerical formula and constant in one place: the air, the Lamb-Oseen constant, the
variable-step BDF2 coefficients, panel centroids and the atomic write (issue 8, item 3)."""

from __future__ import annotations

import functools
import os
import re
import tokenize
from pathlib import Path

import numpy as np
import pytest

import papilio
from papilio import air
from papilio.files import TEMP_MARKER, atomic_output, atomic_write_text, remove_stale_temporaries
from papilio.geometry import panel_centroids
from papilio.numerics import bdf2_coefficients

SRC = Path(papilio.__file__).parent

# (pattern, the one module allowed to hold it). The flyer module (papilio.mechanism.flyer) has
# its own stated air and gravity of Li et al. 2025 and is being moved onto simulate's loop.
ONE_PLACE = [
    (r"1\.25643", "air.py"),
    (r"1\.54e-5", "air.py"),
    (r"9\.80665", "air.py"),
    (r"2\.0\*h1\+h2", "numerics.py"),
    (r"mkstemp|os\.replace\(", "files.py"),
    (r"\[:-1,:-1\]\+\w+\[:-1,1:\]", "geometry.py"),
    (r"\.savefig\(", "canvas.py"),  # every PNG through papilio.viz.canvas.save_png
]


@functools.cache  # tokenized once per run, not once per pattern
def _code_lines(path: Path) -> dict[int, str]:
    """Each line's code without strings, comments and spaces (docstrings may cite numbers)."""
    skip = {tokenize.STRING, tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE,
            getattr(tokenize, "FSTRING_MIDDLE", -1)}
    out: dict[int, str] = {}
    with path.open("rb") as fh:
        for tok in tokenize.tokenize(fh.readline):
            if tok.type not in skip and tok.type != tokenize.ENCODING:
                out[tok.start[0]] = out.get(tok.start[0], "") + tok.string
    return out


@pytest.mark.parametrize(("pattern", "home"), ONE_PLACE)
def test_formula_written_once(pattern: str, home: str) -> None:
    found = []
    for p in SRC.rglob("*.py"):
        if p.name == home or p.name == "flyer.py":
            continue
        for i, code in _code_lines(p).items():
            if re.search(pattern, code):
                found.append(f"{p.relative_to(SRC)}:{i}: {code}")
    assert found == [], f"{pattern!r} outside {home}: {found}"


def test_bdf2_is_exact_for_quadratics_on_variable_steps() -> None:
    # y = 3 t^2 - 2 t + 1, y' = 6 t - 2; second order: exact for any quadratic
    t0, t1, t2 = 0.7, 0.55, 0.2
    y = [3 * t * t - 2 * t + 1 for t in (t0, t1, t2)]
    a0, a1, a2 = bdf2_coefficients(t0 - t1, t1 - t2)
    assert a0 * y[0] + a1 * y[1] + a2 * y[2] == pytest.approx(6 * t0 - 2, rel=1e-13)
    h = 0.1
    assert np.allclose(bdf2_coefficients(h, h), (1.5 / h, -2.0 / h, 0.5 / h), rtol=1e-14)


def test_panel_centroids_of_a_parallelogram_grid() -> None:
    x, y = np.meshgrid(np.linspace(0, 1, 3), np.linspace(0, 2, 5), indexing="ij")
    nodes = np.stack([x + 0.3 * y, y, np.zeros_like(x)], axis=-1)  # sheared grid
    c = panel_centroids(nodes)
    assert c.shape == (2, 4, 3)
    np.testing.assert_allclose(c[0, 0], [0.25 + 0.3 * 0.25, 0.25, 0.0], atol=1e-15)


def test_core_growth_is_4_alpha_delta_nu() -> None:
    assert air.core_growth_rate(10.0) == pytest.approx(4 * 1.25643 * 10 * 1.54e-5, rel=1e-15)
    from papilio.aero.vlm.solver import DEFAULT_CORE_GROWTH
    from papilio.simulate.config import FlowConfig

    assert DEFAULT_CORE_GROWTH == air.core_growth_rate(10.0, FlowConfig().kinematic_viscosity)


def test_atomic_output_mode_and_failure(tmp_path: Path) -> None:
    dest = tmp_path / "sub" / "a.txt"
    atomic_write_text(dest, "one")
    umask = os.umask(0)
    os.umask(umask)
    assert dest.read_text() == "one" and (dest.stat().st_mode & 0o777) == 0o666 & ~umask
    with pytest.raises(RuntimeError), atomic_output(dest) as tmp:
        tmp.write_text("half")
        raise RuntimeError
    assert dest.read_text() == "one"
    assert [p.name for p in dest.parent.iterdir()] == ["a.txt"]


def test_stale_temporaries_removed_and_nothing_else(tmp_path: Path) -> None:
    (tmp_path / "vtk").mkdir()
    stale = [tmp_path / f".results.abc{TEMP_MARKER}.nc",
             tmp_path / "vtk" / f".wings_000001.x1{TEMP_MARKER}.vtp"]
    keep = [tmp_path / "results.nc", tmp_path / ".hidden", tmp_path / "x.tmp"]
    for p in stale + keep:
        p.write_text("x")
    assert sorted(remove_stale_temporaries(tmp_path)) == sorted(stale)
    assert all(p.exists() for p in keep) and not any(p.exists() for p in stale)
