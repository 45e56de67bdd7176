"""sim.cli_errors: one ``error:`` line and exit 2 on bad input, tracebacks only on request."""

import argparse
import os
import subprocess
import sys
from pathlib import Path

import pytest

from sim import cli_errors

UNWRITABLE = Path("/proc/no-such-folder/out.npz")  # nothing can be created under /proc


def _one_error_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("error: ") and "Traceback" not in err
    return lines[0]


def _raising(error: BaseException):
    def main(argv):
        raise error

    return main


@pytest.mark.parametrize("error, status, words", [
    (cli_errors.UsageError("--seed -1 is negative"), 2, "--seed -1 is negative"),
    (ValueError("x.npz: demonstration 3: bad\nsecond line"), 2, "demonstration 3: bad second line"),
    (FileNotFoundError(2, "No such file or directory", "in.npz"), 2,
     "in.npz: No such file or directory"),
    (ZeroDivisionError("division by zero"), 1, "ZeroDivisionError: division by zero"),
])
def test_errors_become_one_line_with_their_status(capsys, monkeypatch, error, status, words):
    monkeypatch.delenv(cli_errors.DEBUG_VARIABLE, raising=False)
    assert cli_errors.run(_raising(error), []) == status
    line = _one_error_line(capsys.readouterr().err)
    assert words in line
    assert ("--debug" in line) == (status == 1)


def test_debug_flag_or_variable_gives_the_traceback(monkeypatch):
    monkeypatch.delenv(cli_errors.DEBUG_VARIABLE, raising=False)
    seen = []

    def main(argv):
        seen.append(argv)
        raise ValueError("bad")

    with pytest.raises(ValueError, match="bad"):
        cli_errors.run(main, ["stats", "--debug", "x"])
    assert seen == [["stats", "x"]]  # the command never sees --debug
    monkeypatch.setenv(cli_errors.DEBUG_VARIABLE, "1")
    with pytest.raises(ValueError):
        cli_errors.run(main, [])
    monkeypatch.setenv(cli_errors.DEBUG_VARIABLE, "0")
    assert cli_errors.run(main, []) == 2


def test_extra_input_errors_exit_2(capsys):
    class Unknown(KeyError):
        pass

    assert cli_errors.run(_raising(Unknown("no experiment x")), [], input_errors=(Unknown,)) == 2
    assert cli_errors.run(_raising(Unknown("no experiment x")), []) == 1
    capsys.readouterr()


def test_parser_errors_are_one_line_and_know_debug(capsys):
    parser = cli_errors.ArgumentParser(prog="tool")
    commands = parser.add_subparsers(dest="command", required=True)
    sub = commands.add_parser("go")
    sub.add_argument("--seed", type=cli_errors.seed, default=0)
    status = cli_errors.run(lambda argv: parser.parse_args(argv) and 0, ["go", "--seed", "-1"])
    assert status == 2
    line = _one_error_line(capsys.readouterr().err)
    assert "--seed" in line and "-1 is negative" in line and "tool go --help" in line
    assert "--debug" in sub.format_help() and "--debug" in parser.format_help()
    assert cli_errors.run(lambda argv: parser.parse_args(argv) and 0, ["--help"]) == 0


@pytest.mark.parametrize("check, text, words", [
    (cli_errors.seed, "-1", "negative"), (cli_errors.seed, "1.5", "not a whole number"),
    (cli_errors.positive_int, "0", "less than 1"), (cli_errors.index, "-2", "negative"),
])
def test_number_types_refuse(check, text, words):
    with pytest.raises(argparse.ArgumentTypeError, match=words):
        check(text)


def test_number_types_accept():
    assert (cli_errors.seed("0"), cli_errors.positive_int("3"), cli_errors.index("0")) == (0, 3, 0)


def test_input_file(tmp_path: Path):
    (tmp_path / "a.npz").write_bytes(b"x")
    assert cli_errors.input_file(str(tmp_path / "a.npz")) == tmp_path / "a.npz"
    with pytest.raises(argparse.ArgumentTypeError, match="b.npz: no such file"):
        cli_errors.input_file(str(tmp_path / "b.npz"))
    with pytest.raises(argparse.ArgumentTypeError, match="is a directory"):
        cli_errors.input_file(str(tmp_path))


def test_output_file_and_folder(tmp_path: Path):
    npz = cli_errors.output_file(".npz")
    (tmp_path / "plain").write_text("a file")
    assert npz(str(tmp_path / "new" / "deeper" / "a.npz")) == tmp_path / "new/deeper/a.npz"
    assert not (tmp_path / "new").exists()  # checking creates nothing
    for text, words in [(str(tmp_path), "is a directory"), (str(tmp_path / "a.csv"), "not .csv"),
                        (str(tmp_path / "plain" / "a.npz"), "plain is a file, not a folder")]:
        with pytest.raises(argparse.ArgumentTypeError, match=words):
            npz(text)
    assert cli_errors.output_folder(str(tmp_path / "new")) == tmp_path / "new"
    with pytest.raises(argparse.ArgumentTypeError, match="is a file, not a folder"):
        cli_errors.output_folder(str(tmp_path / "plain"))
    with pytest.raises(argparse.ArgumentTypeError, match="plain is a file"):
        cli_errors.output_folder(str(tmp_path / "plain" / "sub"))


@pytest.mark.skipif(not Path("/proc/self").exists(), reason="needs Linux /proc")
def test_an_unwritable_place_is_refused_even_as_root():
    with pytest.raises(argparse.ArgumentTypeError, match="cannot write in /proc"):
        cli_errors.output_file(".npz")(str(UNWRITABLE))
    with pytest.raises(argparse.ArgumentTypeError, match="cannot write in /proc"):
        cli_errors.output_folder(str(UNWRITABLE.parent))


def test_read_input_names_the_file(tmp_path: Path):
    path = tmp_path / "in.npz"

    def eof(p):
        raise EOFError("No data left in file")

    def named(p):
        raise ValueError(f"{p}: demonstration 2 has 0 samples")

    with pytest.raises(cli_errors.UsageError, match=r"in.npz: cannot read it \(EOFError: No data"):
        cli_errors.read_input(eof, path)
    with pytest.raises(cli_errors.UsageError, match=r"in.npz: demonstration 2 has 0 samples$"):
        cli_errors.read_input(named, path)
    assert cli_errors.read_input(lambda p: p.name, path) == "in.npz"


def test_a_real_command_line_in_a_subprocess_prints_one_line_or_a_traceback_on_request():
    command = [sys.executable, "-m", "sim.demonstrators", "stats", "/dev/null"]
    env = {k: v for k, v in os.environ.items() if k != cli_errors.DEBUG_VARIABLE}
    quiet = subprocess.run(command, capture_output=True, text=True, timeout=120, env=env)
    assert quiet.returncode == 2
    assert "/dev/null" in _one_error_line(quiet.stderr)
    loud = subprocess.run(command, capture_output=True, text=True, timeout=120,
                          env={**env, cli_errors.DEBUG_VARIABLE: "1"})
    assert loud.returncode != 0 and "Traceback" in loud.stderr


def test_warnings_print_as_one_line_and_the_format_is_restored(monkeypatch):
    import warnings

    monkeypatch.delenv(cli_errors.DEBUG_VARIABLE, raising=False)
    before, seen = warnings.formatwarning, []

    def main(argv):
        seen.append(warnings.formatwarning("no video x.mp4:\n the 'video' extra", UserWarning,
                                           "sim/task/recording.py", 27, "warn(...)"))
        return 0

    assert cli_errors.run(main, []) == 0
    assert seen == ["warning: no video x.mp4: the 'video' extra\n"]
    assert warnings.formatwarning is before


def test_system_exit_keeps_its_status_and_a_message_becomes_an_error_line(capsys):
    assert cli_errors.run(_raising(SystemExit(3)), []) == 3
    assert cli_errors.run(_raising(SystemExit(None)), []) == 0
    assert cli_errors.run(_raising(SystemExit("no such thing")), []) == 2
    assert capsys.readouterr().err == "error: no such thing\n"
