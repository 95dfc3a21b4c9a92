"""Property test over the command line: every bad option value of every command is refused on
one line with exit code 2, never a traceback (issue 8, item 6).

The commands and their options are read from the parser itself (:func:`papilio.cli.
build_parser`), so a command or option added later is covered without editing this file. Each
example gives one option a value that no option of its kind should accept (a non-number for a
number, NaN, infinities and overflowing or absurd numbers, a value outside the choices, an
empty, NUL-holding, unwritable or wrong-kind path); required arguments get such values too.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from papilio.cli import build_parser, main

BAD_INT = ["x", "1.5", "", " ", "1e400", "99999999999999999999", "-99999999999999999999"]
BAD_FLOAT = ["x", "", "nan", "inf", "-inf", "1e400", "6e300", "-6e300"]
BAD_CHOICE = ["not-a-choice"]


def _bad_text(tmp: Path) -> list[str]:
    """Values wrong for a path (input or output) and for a list of numbers alike."""
    a_file = tmp / "a_file.txt"
    if not a_file.exists():  # written once: this is called for every option of every case
        a_file.write_bytes(b"\x00\xff\xfe binary, not TOML \x80")
    return ["", "\x00", "/proc/papilio-no/such", str(a_file), str(a_file / "below")]


def _commands() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(sub.choices)


def _value_options(p: argparse.ArgumentParser) -> list[argparse.Action]:
    """Options and positionals that take one value (flags and --help left out)."""
    out = []
    for a in p._actions:
        if isinstance(a, argparse._SubParsersAction):
            continue  # a nested command: its options are read from its own parser
        if a.nargs == 0 or isinstance(a, argparse._HelpAction):
            continue
        out.append(a)
    return out


def _bad_values(a: argparse.Action, tmp: Path) -> list[str]:
    if a.choices is not None:
        return BAD_CHOICE
    if a.type is int:
        return BAD_INT
    if a.type is float:
        return BAD_FLOAT
    return _bad_text(tmp)


def _argv(cmd: str, target: argparse.Action, value: str, p: argparse.ArgumentParser,
          tmp: Path) -> list[str]:
    """``papilio CMD ...`` with ``target`` = ``value`` and every other required argument
    given a bad value too (so the command cannot start any work)."""
    argv = [cmd]
    for a in _value_options(p):
        if a is target:
            v = value
        elif a.required or (not a.option_strings and a.nargs not in ("?", "*")):
            v = _bad_values(a, tmp)[0]
        else:
            continue
        argv += [a.option_strings[0], v] if a.option_strings else [v]
    return argv


def _cases(tmp: Path) -> list[list[str]]:
    out = []
    for cmd, p in _commands().items():
        nested = [a for a in p._actions if isinstance(a, argparse._SubParsersAction)]
        parsers = [(cmd, p)] + [(f"{cmd} {name}", sp) for a in nested
                                for name, sp in a.choices.items()]
        for name, sp in parsers:
            for a in _value_options(sp):
                for v in _bad_values(a, tmp):
                    out.append(_argv(name, a, v, sp, tmp))
    return out


@pytest.fixture(scope="module")
def cases(tmp_path_factory: pytest.TempPathFactory) -> list[list[str]]:
    """Every bad command line, built once for the module (its files in one folder)."""
    return _cases(tmp_path_factory.mktemp("bad_values"))


def test_every_command_has_options_to_test(cases: list[list[str]]) -> None:
    cmds = _commands()
    assert {"run", "verify", "demo", "plot"} <= set(cmds)
    assert len(cases) > 50


@settings(max_examples=60, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_bad_option_values_are_one_line_exit_2(cases: list[list[str]], tmp_path: Path, capsys,
                                               monkeypatch, data) -> None:
    monkeypatch.chdir(tmp_path)
    argv = data.draw(st.sampled_from(cases))
    words = [w for part in argv[:1] for w in part.split()] + argv[1:]
    try:
        rc = main(words)
    except SystemExit as err:  # argparse refuses the syntax
        rc = err.code
    cap = capsys.readouterr()
    lines = [x for x in cap.err.splitlines() if x.strip()]
    assert rc == 2, (words, rc, cap.err)
    assert len(lines) == 1, (words, cap.err)
    assert "Traceback" not in cap.err and "internal error" not in cap.err, (words, cap.err)
    assert "np.float" not in cap.err and "np.int" not in cap.err, (words, cap.err)  # no reprs


# the inputs named in issue 8 (and what the message must name)
ISSUE_INPUTS = [
    (["run", "cases/yokoyama2013_tethered.toml", "--out", ""], "--out = ''"),
    (["run", "cases/yokoyama2013_tethered.toml", "--out", "/proc/papilio/x"], "--out"),
    (["run", "cases/yokoyama2013_tethered.toml", "--out", "{file}/x"], "is a file"),
    (["run", "cases/yokoyama2013_tethered.toml", "--out", "o", "--flaps", "99999999"],
     "--flaps"),
    (["demo", "--out", "{file}"], "not a folder"),
    (["plot", "{file}", "--out", "{file}"], "DIR = "),  # DIR checked first
    (["mechanism", "sensitivity", "--out", "{file}"], "not a folder"),
    (["mechanism", "--lengths", "6e300,1,1,1,1"], "--lengths"),
    # the lengths are given in mm: the message speaks mm, not metres
    (["mechanism", "--lengths", "60,1,1,1,1"], "= 61 mm"),
    (["verify", "impulsive-start", "--aspect-ratio", "4", "--spanwise", "100000"],
     "--spanwise"),
    (["verify", "impulsive-start", "--aspect-ratio", "4", "--until", "1e9"], "--until"),
    (["verify", "--aspect-ratio", "4"], "only for"),
    (["flyer", "{file}"], "not valid TOML"),
    (["flyer", "--cycles", "99999999999"], "--cycles"),
]


@pytest.mark.parametrize(("argv", "names"), ISSUE_INPUTS)
def test_issue_inputs_one_line(argv: list[str], names: str, tmp_path: Path, capsys,
                               monkeypatch) -> None:
    repo = Path(__file__).resolve().parents[1]
    a_file = tmp_path / "a_file.bin"
    a_file.write_bytes(b"\xff\xfe\x00 not text")
    monkeypatch.chdir(tmp_path)
    argv = [w.replace("{file}", str(a_file)).replace("cases/", f"{repo}/cases/") for w in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert names in err and len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err and "np.float" not in err


def test_closed_pipe_is_one_line(capsys, monkeypatch) -> None:
    """``papilio verify --json | head``: the reader closes the pipe."""
    import papilio.commands.verify as verify

    def closed(*a, **k):
        raise BrokenPipeError(32, "Broken pipe")

    monkeypatch.setattr(verify, "run", closed)  # register() binds the handler by name
    assert main(["verify", "--json"]) == 2
    err = capsys.readouterr().err
    assert "pipe" in err and len(err.strip().splitlines()) == 1


def test_verify_prints_a_progress_line_before_each_group(capsys, monkeypatch) -> None:
    """``papilio verify`` (about 20 s) says on stderr which group of cases it runs, before
    running it; stdout keeps only the table or the JSON."""
    import json

    import papilio.verification as verification
    from papilio.verification.cases import VerificationResult

    seen: list[str] = []

    def fake_run_all(progress=None):  # the groups' order and progress calls of run_all
        rows = []
        for name in ("group one", "group two"):
            progress(name)
            seen.append(capsys.readouterr().err)  # printed before the group runs
            rows.append(VerificationResult(name, 1.0, 1.0, 0.0, 1e-3))
        return rows

    monkeypatch.setattr(verification, "run_all", fake_run_all)
    assert main(["verify", "--json"]) == 0
    assert seen == ["papilio verify: group one ...\n", "papilio verify: group two ...\n"]
    out = capsys.readouterr().out
    assert [r["case"] for r in json.loads(out)] == ["group one", "group two"]
