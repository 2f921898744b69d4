"""tt_envs.provenance: the commit and the machine a training session records."""

from __future__ import annotations

import os
import subprocess

from tt_envs.provenance import git_commit, machine


def test_machine_reads_this_machine():
    m = machine()
    assert m["cores"] == os.cpu_count() and 1 <= m["usable_cores"] <= m["cores"]
    assert isinstance(m["cpu"], str) and m["cpu"]
    assert m["memory_gib"] is None or m["memory_gib"] > 0


def test_git_commit_marks_a_dirty_tree(tmp_path):
    assert git_commit(tmp_path) is None  # not a checkout
    run = lambda *a: subprocess.run(["git", *a], cwd=tmp_path, check=True, capture_output=True)  # noqa: E731
    run("init", "-q")
    (tmp_path / "f.txt").write_text("a")
    run("add", "f.txt")
    run("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", "x")
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=tmp_path, capture_output=True, text=True).stdout.strip()
    assert git_commit(tmp_path) == head
    (tmp_path / "f.txt").write_text("b")
    assert git_commit(tmp_path) == head + "-dirty"
