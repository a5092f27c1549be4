"""The command line's edges: options that cannot swallow positionals, the baseline beside a
folder, help text with defaults for every option, a closed pipe, and argument parsing that
imports no physics."""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

import pytest

from vdc.cli import CLOSED_PIPE, HelpWithDefaults, UsageError, build_parser, main, regress_baseline

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
MY_SUITE = EXAMPLES / "my_suite"
BUILTIN_BASELINE = Path(__file__).resolve().parents[1] / "vdc" / "scenarios" / "baseline.json"


def _commands() -> dict[str, argparse.ArgumentParser]:
    (commands,) = [a for a in build_parser()._actions
                   if isinstance(a, argparse._SubParsersAction)]
    return dict(commands.choices)


@pytest.mark.parametrize("command", ["suite", "regress", "baseline"])
def test_only_takes_one_value_so_the_folder_after_it_stays_a_source(command):
    extra = ["--write", "b.json"] if command == "baseline" else []
    parsed = build_parser().parse_args([command, "--only", "abs_wet_road", str(MY_SUITE), *extra])
    assert parsed.only == ["abs_wet_road"]
    assert parsed.sources == [str(MY_SUITE)]


def test_only_is_repeatable_and_takes_commas():
    parsed = build_parser().parse_args(["suite", "--only", "a,b", "--only", "c", "x.toml"])
    assert parsed.only == ["a", "b", "c"] and parsed.sources == ["x.toml"]


def test_only_refuses_an_empty_name(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["suite", "--only", "a,,b"])
    assert stop.value.code == 2
    assert "expected NAME or NAME,NAME" in capsys.readouterr().err


def test_regress_compares_a_folder_with_the_baseline_beside_it(tmp_path):
    assert regress_baseline([str(MY_SUITE)], None) == MY_SUITE / "baseline.json"
    assert regress_baseline(["abs_dry"], None) == BUILTIN_BASELINE
    assert regress_baseline([str(tmp_path)], None) == BUILTIN_BASELINE  # none beside it
    assert regress_baseline([str(MY_SUITE)], "mine.json") == Path("mine.json")


def test_regress_refuses_to_guess_between_two_folders_baselines(tmp_path):
    for name in ("a", "b"):
        (tmp_path / name).mkdir()
        (tmp_path / name / "baseline.json").write_text("{}")
    with pytest.raises(UsageError, match="name one with --baseline"):
        regress_baseline([str(tmp_path / "a"), str(tmp_path / "b")], None)


def test_regress_of_the_users_folder_passes_on_its_own_baseline_and_says_so(tmp_path, capsys):
    status = main(["regress", str(MY_SUITE), "--only", "abs_wet_road", "--out", str(tmp_path)])
    printed = capsys.readouterr().out
    assert f"comparing with the baseline {MY_SUITE / 'baseline.json'}" in printed
    assert status == 0, printed


def test_every_option_of_every_command_has_help_and_shows_its_default():
    for name, command in _commands().items():
        text = command.format_help()
        for action in command._actions:
            if not action.option_strings or action.help == argparse.SUPPRESS or \
                    isinstance(action, argparse._HelpAction):
                continue
            assert action.help, f"vdc {name} {action.option_strings[0]} has no help"
            shown = HelpWithDefaults("vdc")._get_help_string(action)
            meaningful = not any(action.default is v for v in (None, False))
            if meaningful:
                assert "default:" in shown, f"vdc {name} {action.option_strings[0]}"
                assert str(action.default) in " ".join(text.split()), (name, action.default)


def _vdc(*arguments, **options):
    environment = {**os.environ, "MPLBACKEND": "Agg"}
    return subprocess.Popen([sys.executable, "-m", "vdc", *arguments], env=environment,
                            stderr=subprocess.PIPE, text=True, **options)


def test_a_closed_pipe_ends_quietly_with_the_sigpipe_code():
    """``vdc scenarios | head -0``: the reader is gone before vdc writes."""
    process = _vdc("scenarios", stdout=subprocess.PIPE)
    process.stdout.close()  # the reader closes before the command has imported anything
    _, error = process.communicate(timeout=120)
    assert process.returncode == CLOSED_PIPE == 141
    assert error == "", error


def test_argument_parsing_and_the_builtin_listing_import_no_physics():
    """The import time itself is a benchmark (benchmarks/bench_cli.py); here: which modules."""
    probe = ("import sys; from vdc.cli import build_parser; build_parser().parse_args(['suite']);"
             " import vdc.cli as cli, argparse;"
             " cli._list(argparse.Namespace(export=None, sources=[]));"
             " heavy = [m for m in ('scipy', 'control', 'controllers', 'vdc.plants',"
             " 'vdc.scenarios.spec', 'vdc.maneuvers', 'matplotlib', 'pandas') if m in sys.modules];"
             " print('HEAVY', heavy)")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          check=True, timeout=120)
    assert "abs_dry" in done.stdout
    assert done.stdout.strip().splitlines()[-1] == "HEAVY []", done.stdout
