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


#: the options through which a README command writes a file or folder
OUTPUT_OPTIONS = ("--out", "-o", "--video")


def _readme_outputs() -> list[str]:
    """Every path a README command writes through an :data:`OUTPUT_OPTIONS` option."""
    outs = []
    for line in _readme_commands():
        tokens = shlex.split(line)
        for i, t in enumerate(tokens):
            name, eq, value = t.partition("=")
            if name in OUTPUT_OPTIONS:
                outs.append(value if eq else tokens[i + 1])
    return outs


def test_every_readme_output_lands_where_git_ignores_it():
    """A README command copied as it stands leaves ``git status`` clean: each output path (a file, or
    a folder: ``P/``) is ignored by the checkout's .gitignore (``git check-ignore``, index not read)."""
    import shutil
    import subprocess

    import pytest

    if shutil.which("git") is None or not (REPO_ROOT / ".git").exists():
        pytest.skip("not a git checkout")
    outs = _readme_outputs()
    assert {"runs/towns.png", "DATA", "RUN2"} <= set(outs)  # the parse finds the files and folders the README writes

    def ignored(path: str) -> bool:
        return subprocess.run(["git", "check-ignore", "-q", "--no-index", path], cwd=REPO_ROOT).returncode == 0

    assert [p for p in outs if not (ignored(p) or ignored(p + "/"))] == []
