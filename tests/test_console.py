"""deduction.console: log lines by verbosity, progress as lines in a log."""

import logging

import pytest

from deduction import console


@pytest.mark.parametrize(("argv", "level"), [
    ([], logging.INFO), (["-q"], logging.WARNING), (["x", "--quiet"], logging.WARNING),
    (["-v"], logging.DEBUG), (["--verbose", "y"], logging.DEBUG)])
def test_verbosity_level_from_the_flags(argv, level):
    assert console.verbosity_level(argv) == level


def test_progress_in_a_log_is_lines_not_a_bar(capsys, monkeypatch):
    console.configure_logging(logging.INFO)
    monkeypatch.setattr(console, "LOG_EVERY_SECONDS", 0.0)  # a line for every step
    assert list(console.with_progress(range(3), desc="execute")) == [0, 1, 2]
    out, err = capsys.readouterr()
    lines = out.splitlines()
    assert lines[:3] == [line for line in lines[:3] if line.startswith("execute: ")]
    assert "execute: 3/3 (100 %) done" in lines[-1]
    assert "\r" not in out + err  # no bar redraws in a log


def test_disabled_progress_and_quiet_log_say_nothing(capsys):
    console.configure_logging(logging.WARNING)
    try:
        assert list(console.with_progress([5, 6], desc="x")) == [5, 6]
        logging.getLogger("sim.something").info("hidden")
        logging.getLogger("sim.something").warning("shown")
        assert list(console.with_progress(iter([1]), desc="y", enabled=False)) == [1]
        assert capsys.readouterr().out == "shown\n"
    finally:
        console.configure_logging(logging.INFO)


def test_one_handler_however_often_configured():
    for level in (logging.INFO, logging.DEBUG, logging.INFO):
        console.configure_logging(level)
    names = [h.get_name() for h in logging.getLogger().handlers]
    assert names.count("tool-handling-console") == 1


def test_flags_added_once_to_a_parser():
    import argparse

    parser = argparse.ArgumentParser()
    console.add_verbosity_flags(parser)
    console.add_verbosity_flags(parser)
    assert parser.parse_args(["-q"]).quiet and parser.parse_args(["-v"]).verbose
    with pytest.raises(SystemExit):
        parser.parse_args(["-q", "-v"])  # one or the other


def test_a_quick_loop_logs_nothing(capsys):
    console.configure_logging(logging.INFO)
    assert sum(console.with_progress(range(100), desc="quick")) == 4950
    assert capsys.readouterr().out == ""


def test_a_command_whose_output_is_its_product_logs_to_stderr(capsys):
    console.configure_logging(logging.INFO, to_stderr=True)
    try:
        logging.getLogger("sim.task").info("a step")
        out, err = capsys.readouterr()
        assert (out, err) == ("", "a step\n")
    finally:
        console.configure_logging(logging.INFO)
    logging.getLogger("sim.task").info("back")
    assert capsys.readouterr().out == "back\n"
