"""balloon.check() against `balloon check --json` of the command-line binary, key for key."""
import json
import math
import os

import pytest

import balloon

OPEN_TRIANGLE = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
# A closed cube with one corner pushed through the bottom: only the self-intersection test refuses it.
DENTED_CUBE = ("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 0.5 0.5 -0.5\n"
               "f 1 3 2\nf 2 3 4\nf 5 6 7\nf 6 8 7\nf 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\nf 1 5 3\nf 3 5 7\n"
               "f 2 4 6\nf 4 8 6\n")


def without_seconds(report):
    report = dict(report)
    seconds = report.pop("seconds")
    assert set(seconds) == {"load", "validate", "measure", "cgal_reference"}
    assert all(isinstance(v, float) and v >= 0 for v in seconds.values())
    return report


def cli_report(cli, mesh, *flags):
    run = cli("check", mesh, "--json", *flags)
    assert run.returncode in (0, 1), run.stderr
    report = json.loads(run.stdout)
    return report, run.returncode


# (mesh, python options, the same as command-line flags); mesh paths are relative to the source tree
# or, with "tmp:", files the test writes.
CASES = [
    ("icosphere:2", {}, []),
    ("icosphere:1", {"radius": 2.5, "self_intersections": False}, ["--radius", "2.5", "--no-self-intersections"]),
    ("meshes/bear.obj", {}, []),
    ("meshes/twisty_long.obj", {"weld": False, "threads": "sequential"}, ["--no-weld", "--sequential"]),
    ("meshes/heart_foil.obj", {"reader": "assimp", "keep_largest": True}, ["--reader", "assimp", "--keep-largest"]),
    ("meshes/heart_foil.obj", {"weld_tolerance": 1e-6}, ["--weld-tolerance", "1e-6"]),
    ("tmp:open.obj", {}, []),
    ("tmp:open.obj", {"repair": ["degenerate", "stitch"]}, ["--repair", "degenerate,stitch"]),
    ("tmp:open.obj", {"repair": "all"}, ["--repair", "all"]),
    ("tmp:dent.obj", {}, []),
    ("tmp:dent.obj", {"self_intersections": False}, ["--no-self-intersections"]),
]


@pytest.mark.parametrize("mesh,options,flags", CASES, ids=[f"{m} {' '.join(f)}".strip() for m, _, f in CASES])
def test_check_equals_the_cli_json(cli, source_dir, tmp_path, mesh, options, flags):
    (tmp_path / "open.obj").write_text(OPEN_TRIANGLE)
    (tmp_path / "dent.obj").write_text(DENTED_CUBE)
    path = str(tmp_path / mesh[4:]) if mesh.startswith("tmp:") else (
        mesh if mesh.startswith("icosphere:") else os.path.join(source_dir, mesh))
    expected, status = cli_report(cli, path, *flags)
    got = balloon.check(path, **options)
    assert without_seconds(got) == without_seconds(expected)
    assert got["valid"] == (status == 0)  # the command exits 1 for a defective mesh


def test_check_reports_defects_of_an_open_mesh(tmp_path):
    path = tmp_path / "open.obj"
    path.write_text(OPEN_TRIANGLE)
    report = balloon.check(str(path))
    assert report["valid"] is False
    assert report["counts"]["boundary_edges"] == 3
    assert "boundary_edges" in {d["kind"] for d in report["defects"]}
    assert "cgal" not in report  # no reference measures on an open surface


def test_icosphere_level_3_against_the_sphere():
    # SPEC: level 3 has 642 vertices and misses the sphere's volume by -8.6e-3, its area by -4.8e-3.
    r = 0.5
    report = balloon.check("icosphere:3", radius=r)
    assert report["vertices"] == 642 and report["faces"] == 1280 and report["edges"] == 1920
    volume, area = report["measures"]["volume"], report["measures"]["area"]
    assert volume / (4 / 3 * math.pi * r**3) - 1 == pytest.approx(-8.6e-3, abs=0.05e-3)
    assert area / (4 * math.pi * r**2) - 1 == pytest.approx(-4.8e-3, abs=0.05e-3)
    assert report["measures"]["volume"] == pytest.approx(report["cgal"]["exact_volume"], rel=1e-12)


def test_check_errors():
    with pytest.raises(balloon.IoError, match="no such file"):
        balloon.check("/nonexistent/nope.obj")
    with pytest.raises(balloon.InvalidInput, match="out of range"):
        balloon.check("icosphere:9")
    with pytest.raises(balloon.InvalidInput, match="not a mesh spec"):
        balloon.check("icosphere:two")
    with pytest.raises(balloon.InvalidInput, match="radius"):
        balloon.check("icosphere:2", radius=-1.0)
    with pytest.raises(balloon.InvalidInput, match="reader"):
        balloon.check("icosphere:2", reader="magic")
    with pytest.raises(balloon.InvalidInput, match="threads"):
        balloon.check("icosphere:2", threads="many")
    with pytest.raises(balloon.InvalidInput, match="max_faces"):
        balloon.check("icosphere:2", max_faces=0)
    with pytest.raises(balloon.InvalidInput, match="weld_tolerance"):
        balloon.check("icosphere:2", weld_tolerance=float("nan"))
    with pytest.raises(TypeError):
        balloon.check("icosphere:2", no_such_option=True)


def test_bad_repair_names_the_choices(tmp_path):
    path = tmp_path / "open.obj"
    path.write_text(OPEN_TRIANGLE)
    with pytest.raises(balloon.InvalidInput, match="degenerate, stitch or all, not 'glue'"):
        balloon.check(str(path), repair="glue")
