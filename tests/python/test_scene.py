"""Scenes from Python: load, parse, print (against `balloon simulate --print-scene`), change, refuse."""
import glob
import json
import os

import pytest

import balloon


def print_scene(cli, *args):
    run = cli("simulate", *args, "--print-scene")
    assert run.returncode == 0, run.stderr
    return run.stdout


def test_default_scene_prints_as_the_cli_prints_it(cli):
    scene = balloon.default_scene()
    assert scene.name == "party balloon (default)"
    assert scene.mesh == "icosphere:3" and scene.base_dir == ""
    assert scene.to_json() + "\n" == print_scene(cli)


@pytest.mark.parametrize("name", sorted(os.path.basename(p) for p in glob.glob(
    os.path.join(os.environ.get("BALLOON_SOURCE_DIR", "."), "scenes", "*.json"))))
def test_every_example_scene_loads_as_the_cli_loads_it(cli, source_dir, name):
    path = os.path.join(source_dir, "scenes", name)
    scene = balloon.load_scene(path)
    assert scene.to_json() + "\n" == print_scene(cli, path)
    assert scene.base_dir == os.path.dirname(path)
    # what to_json prints parses back to the same scene
    again = balloon.parse_scene(scene.to_json(), name=path, base_dir=scene.base_dir)
    assert again.to_json() == scene.to_json()
    assert again.body_count == scene.body_count == len(json.load(open(path)).get("bodies", [None]))


def test_scene_list_is_not_empty(source_dir):
    assert len(glob.glob(os.path.join(source_dir, "scenes", "*.json"))) >= 5


def test_parse_scene_fills_defaults_and_reads_keys():
    scene = balloon.parse_scene('{"name": "mine", "solver": {"dt": 0.001, "integrator": "symplectic_euler"}}')
    assert scene.name == "mine" and scene.dt == 0.001 and scene.integrator == "symplectic_euler"
    d = scene.to_dict()
    assert d["solver"]["dt"] == 0.001 and d["envelope"]["mesh"] == "icosphere:3"
    assert balloon.load_scene_json('{"solver": {"duration": 2}}').duration == 2
    assert balloon.parse_scene("{}", name="unnamed").name == "unnamed"


def test_with_changes_merges_keys_and_keeps_the_rest():
    base = balloon.default_scene()
    changed = base.with_changes({"solver": {"dt": 0.004, "duration": 0.5}, "envelope": {"mesh": "icosphere:2"}})
    d, d0 = changed.to_dict(), base.to_dict()
    assert d["solver"]["dt"] == 0.004 and d["solver"]["duration"] == 0.5 and d["envelope"]["mesh"] == "icosphere:2"
    assert d["solver"]["integrator"] == d0["solver"]["integrator"]
    assert d["material"] == d0["material"] and d["envelope"]["radius"] == d0["envelope"]["radius"]
    assert base.dt == 0.002  # the original is unchanged
    moles = base.with_changes({"gas": {"fill": {"overpressure": None, "moles": 0.7}}})
    assert moles.to_dict()["gas"]["fill"] == {"moles": 0.7}


def test_bad_scenes_raise_invalid_input_naming_the_key(write_scene):
    with pytest.raises(balloon.InvalidInput, match=r"solver\.dt"):
        balloon.default_scene().with_changes({"solver": {"dt": -1}})
    with pytest.raises(balloon.InvalidInput, match="dtt"):
        balloon.parse_scene('{"solver": {"dtt": 1}}')
    with pytest.raises(balloon.InvalidInput, match=r"envelope\.mass"):
        balloon.load_scene(write_scene({"envelope": {"mass": -0.1}}))
    with pytest.raises(balloon.InvalidInput, match="line 2, column"):
        balloon.parse_scene('{\n  "solver": {,}\n}')
    with pytest.raises(TypeError):
        balloon.default_scene().with_changes("solver.dt = 1")


def test_missing_scene_file_raises_io_error(tmp_path):
    with pytest.raises(balloon.IoError, match="no such scene file"):
        balloon.load_scene(str(tmp_path / "nope.json"))
    with pytest.raises(OSError):  # IoError is an OSError too
        balloon.load_scene(str(tmp_path))
