"""Issue 24, data loss (D1-D4): nothing is deleted or replaced that the program did not write."""

import json
import os
import shutil
import stat
import subprocess
import sys

import numpy as np
import pytest

from runner import files
from runner.cli import main
from runner.report import folder as report_folder
from runner.report.folder import MARKER, commit, discard, stage


def _previous_report(target, names=("report.md", "data/a.csv")):
    """A folder as a report leaves it: its files and its marker."""
    for name in names:
        (target / name).parent.mkdir(parents=True, exist_ok=True)
        (target / name).write_text("old\n")
    report_folder._write_marker(target, sorted(names))


def _rebuild(target):
    """stage, write a new report, commit: what ``report -o target`` does around its studies.
    Returns the refusal's message, or None when the report was put in place."""
    try:
        work = stage(target)
    except ValueError as error:
        return str(error)
    (work / "data").mkdir()
    (work / "report.md").write_text("new\n")
    (work / "data" / "a.csv").write_text("new\n")
    try:
        commit(work, target)
    except ValueError as error:
        discard(work)
        return str(error)
    return None


def _dead_pid():
    done = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)
    return int(done.stdout)


@pytest.mark.parametrize("name", ["{victim}", "../victim.txt", "data/../../victim.txt",
                                  "data/x/../../../victim.txt", "./../victim.txt"])
def test_d1_the_marker_cannot_name_a_file_outside_the_report(tmp_path, name):
    victim = tmp_path / "victim.txt"
    victim.write_text("precious\n")
    target = tmp_path / "RM"
    target.mkdir()
    (target / MARKER).write_text(json.dumps({"report": "quartercar",
                                             "files": [name.format(victim=victim)]}))
    message = _rebuild(target)
    assert victim.read_text() == "precious\n"
    assert message is not None and "not a file name of a report" in message
    assert sorted(p.name for p in tmp_path.iterdir()) == ["RM", "victim.txt"]  # no leftovers


def test_d1_the_command_line_refuses_such_a_marker_with_one_line(tmp_path, capsys):
    victim = tmp_path / "victim.txt"
    victim.write_text("precious\n")
    target = tmp_path / "RM"
    target.mkdir()
    (target / MARKER).write_text(json.dumps({"report": "quartercar", "files": [str(victim)]}))
    with pytest.raises(ValueError):  # refused before any study is run
        stage(target)
    assert main(["report", "--quick", "--no-pdf", "-o", str(target)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "choose a new or empty folder" in err
    assert victim.read_text() == "precious\n"


def test_d1_the_previous_report_is_removed_as_the_tree_staged_aside(tmp_path, monkeypatch):
    """The old tree goes once it is swapped out; nothing is unlinked by a name read from
    disk (a marker edited between the check and the swap changes nothing)."""
    victim = tmp_path / "victim.txt"
    victim.write_text("precious\n")
    target = tmp_path / "R"
    target.mkdir()
    _previous_report(target)
    work = stage(target)
    (work / "report.md").write_text("new\n")
    (target / MARKER).write_text(json.dumps({"report": "quartercar", "files": [
        "report.md", "data/a.csv", str(victim)]}))
    with pytest.raises(ValueError, match="not a file name of a report"):
        commit(work, target)
    discard(work)
    assert victim.read_text() == "precious\n" and (target / "report.md").read_text() == "old\n"
    _previous_report(target)
    for exchange in (True, False):  # with renameat2, and with two renames
        monkeypatch.setattr(report_folder, "_exchange",
                            report_folder._exchange if exchange else lambda a, b: False)
        assert _rebuild(target) is None
        assert (target / "report.md").read_text() == "new\n"
        assert sorted(p.name for p in tmp_path.iterdir()) == ["R", "victim.txt"]


@pytest.mark.parametrize("link", ["data", "report.md", "data/a.csv"])
def test_d2_a_report_folder_with_a_link_loses_nothing_behind_it(tmp_path, link):
    target = tmp_path / "R"
    target.mkdir()
    _previous_report(target)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "a.csv").write_text("mine\n")
    (elsewhere / "report.md").write_text("mine\n")
    path = target / link
    if path.is_dir():
        shutil.rmtree(path)
    else:
        path.unlink()
    path.symlink_to(elsewhere if link == "data" else elsewhere / path.name)
    before = sorted(p.name for p in tmp_path.iterdir())
    message = _rebuild(target)
    assert (elsewhere / "a.csv").read_text() == "mine\n"
    assert (elsewhere / "report.md").read_text() == "mine\n"
    assert message is not None and "symbolic link" in message and link in message
    assert (target / link).is_symlink()
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_d2_leftovers_of_killed_runs_with_links_are_left_alone(tmp_path):
    dead = _dead_pid()
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "a.csv").write_text("mine\n")
    staging = tmp_path / f".R.building.{dead}.abc"
    staging.mkdir()
    report_folder._write_marker(staging, [])
    (staging / "data").symlink_to(elsewhere)
    old = tmp_path / f".R.old.{dead}"
    old.mkdir()
    _previous_report(old)
    (old / "figures").symlink_to(elsewhere)
    stage(tmp_path / "R")
    assert staging.exists() and old.exists() and (elsewhere / "a.csv").exists()


def test_d3_a_file_written_into_the_target_during_the_build_is_kept(tmp_path):
    target = tmp_path / "R"
    target.mkdir()
    _previous_report(target)
    work = stage(target)
    (work / "report.md").write_text("new\n")
    (target / "notes.txt").write_text("mine\n")  # the user, while the studies run
    with pytest.raises(ValueError, match=r"notes\.txt.*since the report's build began"):
        commit(work, target)
    discard(work)  # (what build does on an error)
    assert (target / "notes.txt").read_text() == "mine\n"
    assert (target / "report.md").read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["R"]  # no hidden .R.building.*


def test_d3_a_file_written_between_the_check_and_the_swap_is_kept(tmp_path, monkeypatch):
    target = tmp_path / "R"
    target.mkdir()
    _previous_report(target)
    work = stage(target)
    (work / "report.md").write_text("new\n")
    exchange = report_folder._exchange
    calls = []

    def late_write(a, b):  # the user writes just after the final check
        if not calls:
            (target / "data" / "late.txt").write_text("mine\n")
        calls.append(a)
        return exchange(a, b)

    monkeypatch.setattr(report_folder, "_exchange", late_write)
    with pytest.raises(ValueError, match=r"late\.txt"):
        commit(work, target)
    discard(work)
    assert (target / "data" / "late.txt").read_text() == "mine\n"
    assert (target / "report.md").read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["R"]


def test_d3_an_empty_target_that_gets_a_file_during_the_build_is_kept(tmp_path):
    target = tmp_path / "R"
    target.mkdir()
    work = stage(target)
    (work / "report.md").write_text("new\n")
    (target / "report.md").write_text("mine\n")
    with pytest.raises(ValueError, match="since the report's build began"):
        commit(work, target)
    discard(work)
    assert sorted(p.relative_to(target).as_posix() for p in target.rglob("*")) == ["report.md"]
    assert (target / "report.md").read_text() == "mine\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["R"]


HEADER, ROWS = ["a", "b"], np.array([[1.0, 2.5], [3.0, -4.0]])
TEXT = "a,b\n1.0,2.5\n3.0,-4.0\n"


@pytest.fixture
def no_replacing_devices(monkeypatch):
    """os.replace refuses to replace anything but a regular file (so that a regression
    fails the test instead of replacing /dev/null)."""
    replace = os.replace

    def guarded(src, dst, *args, **kwargs):
        if os.path.lexists(dst) and not stat.S_ISREG(os.lstat(dst).st_mode):
            raise AssertionError(f"{dst} would be replaced")
        return replace(src, dst, *args, **kwargs)

    monkeypatch.setattr(os, "replace", guarded)


def test_d4_a_fifo_is_written_in_place(tmp_path, no_replacing_devices):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    reader = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)  # (so that the writer does not wait)
    try:
        with pytest.raises(AssertionError, match="would be replaced"):
            os.replace(tmp_path / "missing", fifo)  # (the guard works)
        files.write_csv(fifo, HEADER, ROWS)
        assert os.read(reader, 1 << 16).decode() == TEXT
    finally:
        os.close(reader)
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pipe"]


def test_d4_dev_null_stays_a_character_device(no_replacing_devices):
    files.write_csv("/dev/null", HEADER, ROWS)
    assert stat.S_ISCHR(os.lstat("/dev/null").st_mode)


def test_d4_a_link_to_a_process_stream_is_written_in_place(tmp_path, no_replacing_devices):
    read, write = os.pipe()
    link = tmp_path / "stdout"  # as /dev/stdout -> /proc/self/fd/1
    link.symlink_to(f"/proc/self/fd/{write}")
    try:
        files.write_csv(link, HEADER, ROWS)
        os.close(write)
        write = None
        assert os.read(read, 1 << 16).decode() == TEXT
    finally:
        os.close(read)
        if write is not None:
            os.close(write)
    assert link.is_symlink() and os.readlink(link).startswith("/proc/self/fd/")


def test_d4_a_link_to_a_file_is_followed_and_the_mode_kept(tmp_path):
    old = os.umask(0o022)
    try:
        real = tmp_path / "real.csv"
        real.write_text("old\n")
        real.chmod(0o600)
        link = tmp_path / "out.csv"
        link.symlink_to("real.csv")
        files.write_csv(link, HEADER, ROWS)
        assert link.is_symlink() and os.readlink(link) == "real.csv"
        assert real.read_text() == TEXT and stat.S_IMODE(real.stat().st_mode) == 0o600
        dangling = tmp_path / "new.csv"
        dangling.symlink_to("made.csv")  # a link to a file still to be made: made there
        files.write_csv(dangling, HEADER, ROWS)
        assert dangling.is_symlink() and (tmp_path / "made.csv").read_text() == TEXT
        assert stat.S_IMODE((tmp_path / "made.csv").stat().st_mode) == 0o644
        assert sorted(p.name for p in tmp_path.iterdir()) == ["made.csv", "new.csv",
                                                               "out.csv", "real.csv"]
    finally:
        os.umask(old)


def test_d4_simulate_o_keeps_a_private_file_private(tmp_path):
    old = os.umask(0o022)
    try:
        out = tmp_path / "private.csv"
        out.write_text("")
        out.chmod(0o600)
        inode = out.stat().st_ino
        assert main(["simulate", "--model", "passive", "--road", "step", "--height", "0.1",
                     "--t-end", "0.5", "-o", str(out)]) == 0
        assert stat.S_IMODE(out.stat().st_mode) == 0o600
        assert out.stat().st_ino != inode  # (replaced atomically: a regular file)
        assert out.read_text().startswith("t,xs,xu")
        link = tmp_path / "link.csv"
        link.symlink_to(out)
        assert main(["simulate", "--model", "passive", "--road", "step", "--height", "0.1",
                     "--t-end", "0.5", "-o", str(link)]) == 0
        assert link.is_symlink() and stat.S_IMODE(out.stat().st_mode) == 0o600
    finally:
        os.umask(old)
