"""examples/python/plot_volume.py runs and writes a real PNG of the volume against time."""
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402


def run_example(source_dir, *args):
    script = os.path.join(source_dir, "examples", "python", "plot_volume.py")
    return subprocess.run([sys.executable, script, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True, check=False)


def test_plot_volume_writes_a_png(source_dir, tmp_path):
    png = tmp_path / "volume.png"
    run = run_example(source_dir, "--duration", "0.2", "--out", str(png))
    assert run.returncode == 0, run.stderr
    assert png.stat().st_size > 1000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    image = matplotlib.image.imread(str(png))
    assert image.shape[:2] == (450, 700)  # figsize 7 x 4.5 in at 100 dpi
    assert image[..., :3].std() > 0.01  # something is drawn on it
    # 0.2 s of the default scene in rows of 5 steps of 2 ms: 21 points, the volume growing (inflow)
    assert "21 points, 0.200 s" in run.stdout, run.stdout
    first, last = run.stdout.split("volume ")[1].split(" L")[0].split(" -> ")
    assert float(last) > float(first)


def test_plot_volume_of_a_scene_file_and_its_errors(source_dir, tmp_path):
    png = tmp_path / "latex.png"
    run = run_example(source_dir, os.path.join(source_dir, "scenes", "latex_party_balloon.json"), "--duration",
                      "0.05", "--out", str(png))
    assert run.returncode == 0, run.stderr
    assert png.stat().st_size > 1000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # thistle_gust.json steps 50 ms in rows of 5 steps: cut at 0.1 s, 2 steps, not a whole row
    run = run_example(source_dir, os.path.join(source_dir, "scenes", "thistle_gust.json"), "--duration", "0.1",
                      "--out", str(tmp_path / "gust.png"))
    assert run.returncode == 0, run.stderr
    assert "2 points, 0.100 s" in run.stdout, run.stdout
    run = run_example(source_dir, str(tmp_path / "missing.json"), "--out", str(tmp_path / "x.png"))
    assert run.returncode != 0 and "balloon.IoError" in run.stderr and "no such scene file" in run.stderr
    assert not (tmp_path / "x.png").exists()
