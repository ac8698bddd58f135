"""Shared helpers of the Python module's tests (CTest sets BALLOON_CLI, BALLOON_SOURCE_DIR and
PYTHONPATH; see tests/python/CMakeLists.txt)."""
import json
import os
import subprocess

import pytest


def _env(name):
    value = os.environ.get(name)
    if not value:
        raise RuntimeError(f"{name} is not set: run these tests through CTest (tests/python/CMakeLists.txt)")
    return value


@pytest.fixture(scope="session")
def cli():
    """Runs the `balloon` binary: cli(args...) -> CompletedProcess (text, never raises on status)."""
    binary = _env("BALLOON_CLI")

    def run(*args, cwd=None):
        return subprocess.run([binary, *map(str, args)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True, check=False, cwd=cwd)
    return run


@pytest.fixture(scope="session")
def source_dir():
    return _env("BALLOON_SOURCE_DIR")


@pytest.fixture
def write_scene(tmp_path):
    """write_scene(dict, name="scene.json") -> path of the scene file in the test's folder."""
    def write(scene, name="scene.json"):
        path = tmp_path / name
        path.write_text(json.dumps(scene))
        return str(path)
    return write
