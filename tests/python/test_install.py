"""`cmake --install --component python` puts an importable package in BALLOON_PYTHON_INSTALL_DIR."""
import os
import subprocess
import sys


def test_installed_package_imports_and_runs(tmp_path):
    build, cmake = os.environ["BALLOON_BUILD_DIR"], os.environ["BALLOON_CMAKE"]
    install_dir = os.environ["BALLOON_PYTHON_INSTALL_DIR"]  # relative to the prefix, or absolute
    dest = tmp_path / "dest"  # DESTDIR: nothing lands outside the test's folder, even for an absolute dir
    run = subprocess.run([cmake, "--install", build, "--component", "python", "--prefix", "/opt/balloon"],
                         env=dict(os.environ, DESTDIR=str(dest)), stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True, check=False)
    assert run.returncode == 0, run.stdout
    package = str(dest) + (install_dir if os.path.isabs(install_dir) else os.path.join("/opt/balloon", install_dir))
    installed = sorted(os.listdir(package))
    assert len(installed) == 2 and installed[0] == "__init__.py" and installed[1].startswith("_balloon.")
    assert sum(len(files) for _, _, files in os.walk(dest)) == 2  # the module and the package only
    env = dict(os.environ, PYTHONPATH=os.path.dirname(package))
    code = "import balloon; print(balloon.__file__); print(balloon.check('icosphere:1')['vertices'])"
    run = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, check=False)
    assert run.returncode == 0, run.stderr
    where, vertices = run.stdout.split()
    assert where == os.path.join(package, "__init__.py") and vertices == "42"
