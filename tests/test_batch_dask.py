"""``shapemorph batch --scheduler``: projects rendered on a Dask cluster (two local worker processes), the same
bytes as on one machine, a failing project reported while the others are written, and a worker killed in the
middle of the run: the run still completes and no partial file is left at any target."""

import os
import signal
import threading
import time

import pytest

distributed = pytest.importorskip("distributed")

from app.cli import main, sample_keyframe_paths  # noqa: E402
from shapes_core.project import KeyframeEntry, OutputOptions, Project, save_project  # noqa: E402
from shapes_core.settings import MorphSettings  # noqa: E402

pytestmark = pytest.mark.slow


def projects(folder, pairs=((0, 1), (1, 2), (2, 3)), frames=40):
    paths = sample_keyframe_paths()
    folder.mkdir()
    for i, (a, b) in enumerate(pairs):
        project = Project(
            [KeyframeEntry(paths[a]), KeyframeEntry(paths[b])],
            MorphSettings(n_samples=48),
            OutputOptions(frames=frames),
        )
        save_project(project, folder / f"p{i}.json")
    return folder


def test_a_local_cluster_writes_what_one_machine_writes_and_reports_a_broken_project(tmp_path, capsys):
    folder = projects(tmp_path / "projects")
    (folder / "broken.json").write_text(
        '{"format": "shapemorph-project", "version": 1, "keyframes": [{"image": "gone.png"}, {"image": "gone2.png"}]}'
    )
    out = tmp_path / "out"
    code = main(["batch", "--project", str(folder), "-o", str(out), "--scheduler", "local", "--jobs", "2"])
    err = capsys.readouterr().err
    assert code == 1
    assert "broken.json: FAILED" in err and "gone.png" in err and "missing: " + str(out / "broken.gif") in err
    assert sorted(p.name for p in out.iterdir()) == ["p0.gif", "p1.gif", "p2.gif"]
    assert main(["batch", "--project", str(folder / "p1.json"), "-o", str(tmp_path / "one.gif"), "--quiet"]) == 0
    assert (tmp_path / "one.gif").read_bytes() == (out / "p1.gif").read_bytes()


def test_a_worker_killed_mid_run_does_not_lose_or_corrupt_an_output(tmp_path, capsys):
    folder = projects(tmp_path / "projects", pairs=((0, 1), (1, 2), (2, 3), (3, 0), (0, 2), (1, 3)), frames=90)
    out = tmp_path / "out"
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = distributed.Client(cluster)
    killed = []
    pids = client.run(os.getpid)  # worker address -> its process

    def kill_a_busy_worker():
        deadline = time.time() + 60
        while time.time() < deadline and not killed:
            busy = [w for w, tasks in client.processing().items() if tasks and w in pids]
            if busy:
                os.kill(pids[busy[0]], signal.SIGKILL)  # no cleanup of any kind: as a machine that dies
                killed.append(busy[0])
            time.sleep(0.02)

    killer = threading.Thread(target=kill_a_busy_worker)
    try:
        killer.start()
        code = main(["batch", "--project", str(folder), "-o", str(out), "--scheduler", cluster.scheduler_address])
        killer.join()
    finally:
        client.close()
        cluster.close()
    err = capsys.readouterr().err
    assert killed, "no worker was killed"
    names = sorted(p.name for p in out.iterdir())
    if code == 0:
        assert names == [f"p{i}.gif" for i in range(6)]  # every task that died was run again elsewhere
    else:  # a project that failed too often is named, and only the complete outputs are there
        assert "missing:" in err
    for name in names:
        assert name.endswith(".gif") and (out / name).read_bytes()[:6] == b"GIF89a"
        assert (out / name).read_bytes()[-1:] == b";"  # the GIF trailer: a whole file, not a partial one
