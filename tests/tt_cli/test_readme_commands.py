"""Every ``thinktwice`` command the README shows exists and takes the options written beside it: the
subcommand path is walked in the CLI's click tree, ``--help`` on it exits 0, and each ``--option`` on
the README line is one of that command's (a renamed flag fails here, not in a user's terminal)."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import typer

from tt_cli.main import app, main

REPO_ROOT = Path(__file__).resolve().parents[2]


def _readme_commands() -> list[str]:
    text = (REPO_ROOT / "README.md").read_text()
    lines, cont = [], ""
    for block in re.findall(r"```bash\n(.*?)```", text, re.S):
        for line in block.splitlines():
            line = cont + line.split("  #")[0].strip()
            cont = ""
            if line.endswith("\\"):
                cont = line[:-1] + " "
                continue
            for part in line.split("&&"):
                part = part.strip()
                if part.startswith("thinktwice "):
                    lines.append(part)
    return lines


def test_the_readme_shows_commands():
    assert len(_readme_commands()) >= 15


def test_every_readme_command_parses_and_takes_its_options(capsys):
    root = typer.main.get_command(app)
    for line in _readme_commands():
        tokens = shlex.split(line)[1:]
        cmd, path = root, []
        while tokens and hasattr(cmd, "commands") and tokens[0] in cmd.commands:
            cmd = cmd.commands[tokens[0]]
            path.append(tokens.pop(0))
        runnable = not hasattr(cmd, "commands") or getattr(cmd, "invoke_without_command", False)
        assert path and runnable, f"README: {line!r} names no command"
        assert main([*path, "--help"]) == 0, line
        capsys.readouterr()
        opts = {o for p in cmd.params for o in (*p.opts, *p.secondary_opts)}
        for t in tokens:
            if t.startswith("--"):
                assert t.split("=")[0] in opts, f"README: {line!r}: {t} is not an option of thinktwice {' '.join(path)}"


def test_bare_towns_lists_the_presets(capsys):
    assert main(["towns"]) == 0
    assert "town05" in capsys.readouterr().out
