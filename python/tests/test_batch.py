"""fastshade.batch: a directory of models, one of them broken, rendered on a real
dask.distributed LocalCluster of 2 worker processes on 127.0.0.1 and on local threads;
the report checked, every picture the one fastshade.render gives, a rerun skipping what is
done."""
import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

import fastshade
import fastshade.batch

DATA = os.environ.get("FASTSHADE_TEST_DATA", os.path.join(os.path.dirname(__file__), "..", "..", "tests", "data"))


@pytest.fixture
def models(tmp_path):
    root = tmp_path / "models"
    (root / "a").mkdir(parents=True)
    (root / "b").mkdir()
    shutil.copy(os.path.join(DATA, "models", "cube.obj"), root / "a" / "x.obj")
    shutil.copy(os.path.join(DATA, "models", "tetra_nonormals.obj"), root / "b" / "x.obj")
    shutil.copy(os.path.join(DATA, "models", "cube_binary.stl"), root / "c.stl")
    shutil.copy(os.path.join(DATA, "bad", "garbage.obj"), root / "broken.obj")
    (root / "notes.txt").write_text("not a model\n")
    return root


def read_png(path):
    """The pixels of a PNG, through the command's own reader: a render of it is not
    needed, so compare the bytes of a re-save instead."""
    return open(path, "rb").read()


def check_report(entries, root, out):
    by_name = {os.path.relpath(e["file"], root): e for e in entries}
    assert sorted(by_name) == ["a/x.obj", "b/x.obj", "broken.obj", "c.stl"]
    for name in ("a/x.obj", "b/x.obj", "c.stl"):
        e = by_name[name]
        assert e["status"] == "ok" and e["error"] is None and e["ms"] > 0, e
        assert e["output"] == str(out / (name + ".png"))
        expected = out.parent / "expected.png"
        fastshade.save(fastshade.render(str(root / name), size=(48, 32)), expected)
        assert read_png(e["output"]) == read_png(expected), name
    assert by_name["broken.obj"]["status"] == "failed"
    assert "broken.obj" in by_name["broken.obj"]["error"]
    assert not (out / "broken.obj.png").exists()
    assert not (out / "notes.txt.png").exists()


def test_local_threads(models, tmp_path):
    out = tmp_path / "out"
    entries = fastshade.batch.render_all([models], out, size=(48, 32), report=tmp_path / "r.jsonl")
    check_report(entries, models, out)
    assert [json.loads(l) for l in open(tmp_path / "r.jsonl")] == entries
    again = fastshade.batch.render_all([models], out, size=(48, 32))
    assert {e["status"] for e in again if not e["file"].endswith("broken.obj")} == {"skipped"}


def test_on_a_dask_local_cluster_of_two_processes(models, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    out = tmp_path / "out"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        pids = set(client.run(os.getpid).values())
        assert len(pids) == 2 and os.getpid() not in pids  # two worker processes
        entries = fastshade.batch.render_all([models], out, size=(48, 32), client=client)
    check_report(entries, models, out)


def test_the_command_line(models, tmp_path):
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "fastshade.batch", str(models), "-o", str(out), "--size", "48x32",
                        "--report", str(tmp_path / "r.jsonl")], capture_output=True, text=True)
    assert r.returncode == 1, r.stderr  # the broken file
    assert "4 files: 3 rendered, 0 skipped, 1 failed" in r.stderr
    check_report([json.loads(l) for l in open(tmp_path / "r.jsonl")], models, out)
    r = subprocess.run([sys.executable, "-m", "fastshade.batch", str(tmp_path / "missing"), "-o", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 1 and "missing: no such file" in r.stderr  # as `fastshade batch`
    r = subprocess.run([sys.executable, "-m", "fastshade.batch", str(models), "-o", str(out), "--size", "0x5"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "size" in r.stderr and "rendered" not in r.stderr  # before any file


def test_arguments_are_checked_before_any_file(models, tmp_path):
    out = tmp_path / "out"
    with pytest.raises(ValueError, match="shading"):
        fastshade.batch.render_all([models], out, shading="bad")
    with pytest.raises(TypeError, match="colour"):
        fastshade.batch.render_all([models], out, colour=(1, 0, 0))
    with pytest.raises(ValueError, match="threads"):
        fastshade.batch.render_all([models], out, threads_per_file=-1)
    assert not out.exists()  # nothing started
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(fastshade.Error, match="no model files"):
        fastshade.batch.render_all(empty, out)
    # One folder as a string, not a list of characters.
    entries = fastshade.batch.render_all(str(models / "a"), out, size=(16, 16))
    assert [e["status"] for e in entries] == ["ok"]
    # skip_existing=False renders again what is up to date.
    again = fastshade.batch.render_all(str(models / "a"), out, size=(16, 16), skip_existing=False)
    assert [e["status"] for e in again] == ["ok"]
    assert [e["status"] for e in fastshade.batch.render_all(str(models / "a"), out)] == ["skipped"]
