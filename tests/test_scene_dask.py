"""Scenes on dask (extra ``luxkit[dask]``): bit for bit the serial run, shadows included."""

from __future__ import annotations

import json
import sys
import time

import numpy as np
import pytest
import trimesh
from typer.testing import CliRunner

from cli.main import app
from conftest import REPO, SAMPLES
from luxkit import InputError, _dask, read
from luxkit.illuminance import Luminaire
from luxkit.scene import LuminaireEntry, ResourceLimits, Scene, SceneSurface, load_scene
from luxkit.surfaces import Grid, MeshSurface

distributed = pytest.importorskip("distributed")

OFFICE = REPO / "data" / "scenes" / "office.toml"
runner = CliRunner()


@pytest.fixture(scope="module")
def cluster():
    """Two in-process workers of one thread each, reachable over TCP (for --scheduler)."""
    with distributed.LocalCluster(processes=False, n_workers=2, threads_per_worker=1,
                                  host="127.0.0.1", protocol="tcp",
                                  dashboard_address=None) as c:
        yield c


@pytest.fixture(scope="module")
def client(cluster):
    with distributed.Client(cluster) as c:
        yield c


@pytest.fixture(scope="module")
def office():
    return load_scene(OFFICE)


@pytest.fixture(scope="module")
def office_serial(office):
    return office.compute(interreflections=False)


def site(n_lum: int = 50, n_side: int = 141) -> Scene:
    """A small generated site: streetlights on a 10 m grid, box buildings, a ground grid of
    n_side^2 points, a building's faces as a mesh surface and a cylindrical grid."""
    dist = read(SAMPLES / "streetlight.ies")
    side = int(np.ceil(np.sqrt(n_lum)))
    lums = [Luminaire(dist, position=(10.0 * (k % side) + 5, 10.0 * (k // side) + 5, 6.0),
                      direction=(0, 0, -1), name=f"pole[{k}]") for k in range(n_lum)]
    size = 10.0 * side
    boxes = [trimesh.creation.box(extents=(6, 4, h), transform=trimesh.transformations
                                  .translation_matrix((x, y, h / 2)))
             for x, y, h in ((12, 17, 8), (33, 40, 5), (55, 22, 12), (41, 61, 7))]
    surfaces = [SceneSurface("ground", Grid((0, 0, 0), (size, 0, 0), (0, size, 0),
                                            spacing_m=size / n_side)),
                SceneSurface("building", MeshSurface(boxes[2], max_edge_m=1.0), mesh="b2"),
                SceneSurface("cylinders", Grid((0, 0, 1.5), (size, 0, 0), (0, size, 0),
                                               spacing_m=5.0), mode="cylindrical")]
    return Scene(meshes={f"b{k}": b for k, b in enumerate(boxes)}, occluders=boxes,
                 luminaires=lums, entries=[LuminaireEntry("poles", "streetlight.ies",
                                                          tuple(lums))],
                 surfaces=surfaces, source="site", limits=ResourceLimits(pairs=10 ** 10))


def _same(a, b) -> bool:
    return len(a.lux) == len(b.lux) and all(np.array_equal(x, y) for x, y in zip(a.lux, b.lux))


@pytest.mark.parametrize("chunk_points", [97, 1000, 1 << 16])
def test_office_on_two_workers_is_bit_identical_with_shadows(office, office_serial, client,
                                                              chunk_points):
    got = office.compute(interreflections=False, client=client, chunk_points=chunk_points)
    assert office.occluders and _same(got, office_serial)
    assert got.stats == office_serial.stats and got.warnings == office_serial.warnings
    assert sorted(got.worker_kernel_s) == sorted(client.scheduler_info()["workers"])
    assert office_serial.worker_kernel_s is None


def test_a_generated_site_on_two_workers_is_bit_identical_with_shadows(client):
    sc = site()
    assert sc.n_points > 20_000
    serial = sc.compute(interreflections=False)
    unshadowed = sc.compute(interreflections=False, shadows=False)
    assert not np.array_equal(serial.lux[0], unshadowed.lux[0])  # the buildings matter
    got = sc.compute(interreflections=False, client=client, chunk_points=3001)
    assert _same(got, serial) and got.stats == serial.stats
    flat = sc.compute(interreflections=False, shadows=False, client=client, chunk_points=5000)
    assert _same(flat, unshadowed)


def test_interreflections_stay_serial_and_add_to_the_same_direct_light(client):
    room = trimesh.creation.box(extents=(4, 3, 2.5), transform=trimesh.transformations
                                .translation_matrix((2, 1.5, 1.25)))
    room.invert()  # the faces look into the room
    lum = Luminaire(read(SAMPLES / "downlight.ies"), position=(2, 1.5, 2.4))
    sc = Scene(meshes={"room": room}, occluders=[room], luminaires=[lum],
               reflectance={"room": np.full(len(room.faces), 0.5)}, source="room",
               surfaces=[SceneSurface("floor", Grid((0, 0, 0.8), (4, 0, 0), (0, 3, 0),
                                                    spacing_m=0.25))])
    serial = sc.compute(patch_size_m=1.0)
    got = sc.compute(patch_size_m=1.0, client=client, chunk_points=50)
    assert got.interreflections and np.any(got.indirect_lux[0] > 0)
    assert np.array_equal(got.direct_lux[0], serial.direct_lux[0])
    assert np.array_equal(got.lux[0], serial.lux[0]) and got.stats == serial.stats


def test_progress_counts_the_pairs_and_the_workers(office, client):
    seen = []
    office.compute(interreflections=False, client=client, chunk_points=500,
                   progress=lambda stage, done, total: seen.append((stage, done, total)))
    pairs = office.n_points * len(office.luminaires)
    assert [s for s in seen if s[0] == "kernels"][-1] == ("kernels", 2, 2)
    direct = [s for s in seen if s[0] == "illuminance"]
    assert direct[-1] == ("illuminance", pairs, pairs)
    assert [d for _, d, _ in direct] == sorted(d for _, d, _ in direct)


def test_chunk_points_below_one_is_refused(office, client):
    with pytest.raises(InputError, match="chunk_points must be at least 1, found 0"):
        office.compute(interreflections=False, client=client, chunk_points=0)


def test_a_job_sent_to_a_worker_process_gives_the_same_office(office, office_serial):
    """What a worker process gets (dask's serialisation: new meshes, an Occluder built
    there, maybe read-only arrays) computes the serial run's lux (the benchmark runs real
    worker processes: benchmarks/bench_dask.py)."""
    from distributed.protocol import deserialize, serialize

    from luxkit.scene.chunks import DirectJob as _DirectJob, _chunk, chunk_lux as _chunk_lux

    def sent(obj):
        return deserialize(*serialize(obj))

    job = sent(_DirectJob(office.luminaires, office.occluders))
    assert job.occluder() is not None and job.meshes[0] is not office.occluders[0]
    for s, expected in zip(office.surfaces, office_serial.lux):
        nrm = None if s.mode == "cylindrical" else s.surface.normals
        parts = [_chunk_lux(job, sent(_chunk(s.surface.points, nrm, a, a + 700, s.mode,
                                             s.axis)))[0]
                 for a in range(0, len(expected), 700)]
        assert np.array_equal(np.concatenate(parts), expected), s.name


def _json(args):
    result = runner.invoke(app, ["illuminance", str(OFFICE), "--direct-only", "--json", *args])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_cli_scheduler_gives_the_serial_report(cluster, tmp_path):
    serial_csv, dask_csv = tmp_path / "serial.csv", tmp_path / "dask.csv"
    serial = _json(["--csv", str(serial_csv)])
    got = _json(["--csv", str(dask_csv), "--scheduler", cluster.scheduler_address])
    assert [o["bytes"] for o in got.pop("outputs")] == [o["bytes"] for o in serial.pop("outputs")]
    assert got == serial and dask_csv.read_bytes() == serial_csv.read_bytes()


@pytest.mark.parametrize("args, message", [
    (["--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], "give --workers or --scheduler, "
                                                             "not both"),
    (["--workers", "0"], "--workers must be at least 1, found 0"),
])
def test_cli_bad_dask_options_are_usage_errors(args, message):
    result = runner.invoke(app, ["illuminance", str(OFFICE), *args])
    assert result.exit_code == 2 and result.stderr.strip() == f"luxkit: error: {message}"


def test_cli_dask_options_need_a_scene():
    result = runner.invoke(app, ["illuminance", "--luminaire", str(SAMPLES / "downlight.ies"),
                                 "--position", "0,0,3", "--points", "p.csv", "--workers", "2"])
    assert result.exit_code == 2 and "need a scene file" in result.stderr


def test_without_dask_the_flags_say_what_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed fails
    with pytest.raises(InputError, match=r"pip install 'luxkit\[dask\]'"):
        with _dask.client(workers=2):
            pass
    result = runner.invoke(app, ["illuminance", str(OFFICE), "--workers", "2"])
    assert result.exit_code == 1
    assert result.stderr.strip() == ("luxkit: error: --workers and --scheduler need dask: "
                                     "pip install 'luxkit[dask]'")


def test_without_the_flags_no_cluster_is_made(monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)
    with _dask.client() as c:
        assert c is None


def _times(shared, x):
    if x == 7:
        raise InputError("seven is refused")
    if x > 7:  # later items take a while, so the error of 7 arrives before they are all fed
        time.sleep(0.05)  # (without it a loaded machine could finish all 50 first: CI once did)
    return x * shared


def test_ordered_map_keeps_the_order_a_window_and_the_errors(client):
    fed = []

    def items(n):
        for x in range(n):
            fed.append(x)
            yield x

    arrived = []
    got = _dask.ordered_map(client, _times, 10, items(7), in_flight=2,
                            done=lambda k, r: arrived.append((k, r)))
    assert got == [10 * x for x in range(7)] and sorted(arrived) == list(enumerate(got))
    assert _dask.ordered_map(client, _times, 10, []) == []
    with pytest.raises(InputError, match="seven is refused"):
        _dask.ordered_map(client, _times, 10, items(50), in_flight=3)
    assert len(fed) < 7 + 50  # the rest of the items were never cut
