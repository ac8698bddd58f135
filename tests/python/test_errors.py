"""The exceptions: C++'s hierarchy (include/balloon/errors.hpp) and messages, as Python types."""
import pytest

import balloon


def test_hierarchy_mirrors_the_cpp_one():
    assert issubclass(balloon.Error, RuntimeError)
    for cls in (balloon.InvalidInput, balloon.IoError, balloon.SolverDiverged, balloon.OutOfModelRange):
        assert issubclass(cls, balloon.Error)
    assert issubclass(balloon.OutOfModelRange, balloon.InvalidInput)
    assert issubclass(balloon.InvalidInput, ValueError) and issubclass(balloon.IoError, OSError)
    assert not issubclass(balloon.SolverDiverged, balloon.InvalidInput)
    assert not issubclass(balloon.IoError, balloon.InvalidInput)
    assert balloon.InvalidInput.__module__ == "balloon" and balloon.IoError.__name__ == "IoError"
    assert "precondition" in balloon.InvalidInput.__doc__


@pytest.mark.parametrize("scene,kind", [
    ('{"solver": {"dt": 0}}', balloon.InvalidInput),
    ('{"material": {"k": 300, "model": "neo_hookean"}}', balloon.InvalidInput),
    ('{"gas": {"fill": {"overpressure": -200000}}}', balloon.InvalidInput),
    ('{"ambient": {"model": "standard_atmosphere"}, "envelope": {"position": [0, 0, -9000]}}',
     balloon.OutOfModelRange),
    ('{"envelope": {"mesh": "missing.obj"}}', balloon.IoError),
    ('[1, 2', balloon.InvalidInput),
])
def test_messages_are_the_cli_messages(cli, tmp_path, scene, kind):
    path = tmp_path / "bad.json"
    path.write_text(scene)
    run = cli("simulate", path, "--out", tmp_path / "out", "--quiet")
    assert run.returncode == 2
    with pytest.raises(balloon.Error) as e:
        balloon.Simulation(balloon.load_scene(str(path)))
    assert type(e.value) is kind
    assert run.stderr == f"balloon: {e.value}\n"
