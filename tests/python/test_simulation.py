"""balloon.Simulation against `balloon simulate` of the same scene: the time series row for row,
the final state, the pop, a divergence, a model chosen for a tolerance."""
import csv
import json
import math
import os
import threading
import time

import numpy as np
import pytest

import balloon

# struct Diagnostics (include/balloon/physics/simulation.hpp), every field.
DIAGNOSTICS_KEYS = {"time", "volume", "area", "pressure", "gauge", "moles", "max_strain", "max_strain_edge",
                    "max_strain_triangle", "centroid", "velocity", "drag_area", "kinetic", "potential",
                    "gravity_energy", "energy", "momentum"}

# timeseries.csv's columns and their printf formats (src/io/runner.cpp)
COLUMNS = ["t", "volume", "area", "pressure", "gauge", "moles", "max_strain", "cx", "cy", "cz", "vx", "vy", "vz",
           "drag_area", "energy"]


def row_of(d):
    values = [d["time"], d["volume"], d["area"], d["pressure"], d["gauge"], d["moles"], d["max_strain"],
              *d["centroid"], *d["velocity"], d["drag_area"], d["energy"]]
    return ["%.9g" % v for v in values[:-1]] + ["%.12g" % values[-1]]


def run_cli(cli, scene_path, out):
    run = cli("simulate", scene_path, "--out", out, "--quiet")
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(out, "timeseries.csv")) as f:
        rows = list(csv.reader(f))
    assert rows[0] == COLUMNS
    return run, summary, rows[1:]


def rel(a, b, scale=None):
    return abs(a - b) / (scale if scale is not None else max(abs(a), abs(b)))


SHORT = {"solver": {"duration": 0.1}, "output": {"frame_every": 0}}  # the default scene, 50 steps of 2 ms


def test_stepping_matches_the_cli_time_series(cli, write_scene, tmp_path):
    path = write_scene(SHORT)
    run, summary, rows = run_cli(cli, path, str(tmp_path / "out"))
    assert run.returncode == 0 and summary["status"] == "completed", run.stderr
    scene = balloon.load_scene(path)
    sim = balloon.Simulation(scene)
    every = scene.series_every
    assert sim.total_steps == summary["steps"] == 50 and every == 5
    got = [row_of(sim.diagnostics())]
    while sim.steps < sim.total_steps:
        assert sim.step(every) == every
        got.append(row_of(sim.diagnostics()))
    assert len(got) == len(rows) == 11
    for mine, theirs in zip(got, rows):
        assert mine == theirs  # every column as printed (9 significant digits; energy 12)
    # the final state at full precision (summary.json holds doubles as round-trip decimals)
    final, d = summary["final"], sim.diagnostics()
    radius = (3 * d["volume"] / (4 * math.pi)) ** (1 / 3)
    assert rel(d["volume"], final["volume"]) <= 1e-12
    assert rel(d["gauge"], final["gauge_pressure"]) <= 1e-12
    for mine, theirs in zip(d["centroid"], final["centroid"]):
        assert rel(mine, theirs, scale=radius) <= 1e-12
    for mine, theirs in zip(d["velocity"], final["velocity"]):
        assert rel(mine, theirs, scale=max(1.0, final["speed"])) <= 1e-12
    assert sim.time == pytest.approx(0.1, rel=1e-12) and summary["simulated_time"] == sim.time
    assert sim.drag_method == summary["drag_area"]["method"]
    assert sim.stability_limit() == pytest.approx(summary["solver"]["stability_limit"], rel=0.05)


def test_arrays_and_diagnostics():
    sim = balloon.Simulation(balloon.default_scene())
    X, Vel, F = sim.positions, sim.velocities, sim.faces
    assert X.shape == (642, 3) and X.dtype == np.float64  # icosphere level 3 (SPEC: 642 vertices)
    assert Vel.shape == (642, 3) and not Vel.any()  # at rest
    assert F.shape == (1280, 3) and F.dtype == np.int32
    assert np.allclose(np.linalg.norm(X - X.mean(axis=0), axis=1), 0.15, rtol=1e-12)  # radius 0.15 m
    d = sim.diagnostics()
    assert set(d) == DIAGNOSTICS_KEYS
    a, b, c = X[F[:, 0]], X[F[:, 1]], X[F[:, 2]]
    volume = np.einsum("ij,ij->i", np.cross(a - X.mean(0), b - X.mean(0)), c - X.mean(0)).sum() / 6
    assert d["volume"] == pytest.approx(volume, rel=1e-12)
    assert d["time"] == 0 and sim.time == 0 and sim.steps == 0 and not sim.popped and sim.pop_event is None
    assert sim.step(3) == 3 and sim.steps == 3 and sim.time == pytest.approx(0.006, rel=1e-12)
    assert sim.step() == 1 and sim.step(0) == 0 and sim.steps == 4
    moved = sim.positions
    assert moved.shape == X.shape and not np.array_equal(moved, X)
    assert sim.velocities.any()
    moved[:] = 0  # a copy: the simulation is untouched
    assert sim.positions.any()
    assert np.array_equal(sim.faces, F)
    assert sim.model is None and sim.scene.to_json() == balloon.default_scene().to_json()
    with pytest.raises(balloon.InvalidInput):
        sim.step(-1)


def test_pop_matches_the_cli(cli, write_scene, tmp_path):
    path = write_scene({"solver": {"duration": 2}, "output": {"frame_every": 0}, "material": {"pop_stretch": 1.1}})
    _, summary, rows = run_cli(cli, path, str(tmp_path / "out"))
    assert summary["status"] == "popped"
    sim = balloon.Simulation(balloon.load_scene(path))
    taken = sim.step(10 * summary["steps"])  # stops at the pop (solver.after_pop "stop")
    assert taken == summary["steps"] and sim.popped
    pop, theirs = sim.pop_event, summary["pop"]
    assert set(pop) == set(theirs) == {"time", "edge", "triangle", "position", "stretch", "strain"}
    assert pop["edge"] == theirs["edge"] and pop["triangle"] == theirs["triangle"] == -1
    assert pop["time"] == theirs["time"] and pop["stretch"] == theirs["stretch"]
    assert list(pop["position"]) == theirs["position"]
    assert pop["stretch"] > 1.1
    assert row_of(sim.diagnostics()) == rows[-1]
    assert sim.step(5) == 0  # stopped at the pop
    assert sim.step(2, stop_at_pop=False) == 2  # the deflated envelope falls on
    assert sim.steps == taken + 2


def test_divergence_raises_solver_diverged_as_the_cli_reports_it(cli, write_scene, tmp_path):
    # explicit Euler at ~70x its stability limit (about 1.5e-4 s for this envelope)
    path = write_scene({"solver": {"integrator": "explicit_euler", "dt": 0.01, "duration": 1},
                        "output": {"frame_every": 0}})
    run, summary, _ = run_cli(cli, path, str(tmp_path / "out"))
    assert run.returncode == 3 and summary["status"] == "diverged"
    sim = balloon.Simulation(balloon.load_scene(path))
    with pytest.raises(balloon.SolverDiverged) as e:
        sim.step(summary["steps"] + 10)
    assert str(e.value) == summary["message"]
    assert "explicit_euler diverged" in str(e.value) and "stability limit" in str(e.value)
    assert isinstance(e.value, balloon.Error) and not isinstance(e.value, balloon.InvalidInput)
    assert sim.steps == summary["steps"]  # the state before the failing step
    assert np.isfinite(sim.positions).all()


def test_tolerance_chooses_the_model_as_the_cli_does(cli, write_scene, tmp_path):
    path = write_scene({"solver": {"duration": 0.2, "tolerance": 0.05}, "output": {"frame_every": 0}})
    _, summary, _ = run_cli(cli, path, str(tmp_path / "out"))
    theirs = summary["model"]
    sim = balloon.Simulation(balloon.load_scene(path))
    model = sim.model
    assert model is not None and model["tolerance"] == 0.05
    assert model["level"] == theirs["mesh"]["level"] and model["drag_area"] == theirs["drag"]["method"]
    implicit = [a for a in model["alternatives"] if a["integrator"] == "implicit_euler"]
    implicit_cli = [a for a in theirs["alternatives"] if a["integrator"] == "implicit_euler"]
    assert implicit[0]["dt"] == implicit_cli[0]["dt"]  # from the pilots' Richardson estimate: deterministic
    assert sim.scene.dt == model["dt"] and sim.scene.integrator == model["integrator"]
    assert sim.scene.tolerance == 0  # the chosen scene: its model is fixed
    assert sim.faces.shape[0] == 20 * 4 ** model["level"]
    # The integrator is chosen by timed costs; where both chose the same, the runs agree.
    if model["integrator"] == theirs["time"]["integrator"] and model["dt"] == theirs["time"]["dt"]:
        sim.step(sim.total_steps)
        assert sim.steps == summary["steps"]
        assert rel(sim.diagnostics()["volume"], summary["final"]["volume"]) <= 1e-12


def test_step_releases_the_gil():
    scene = balloon.default_scene().with_changes({"envelope": {"mesh": "icosphere:4"}})
    sim = balloon.Simulation(scene)
    t0 = time.perf_counter()
    sim.step(2)
    per_step = (time.perf_counter() - t0) / 2
    n = max(2, int(0.6 / per_step))  # about 0.6 s of stepping
    count, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < 0.05:
        count += 1
    rate = count / 0.05  # loop turns per second of this thread
    started, done = threading.Event(), threading.Event()
    timing = {}

    def work():
        started.set()
        t = time.perf_counter()
        sim.step(n)
        timing["step"] = time.perf_counter() - t
        done.set()
    worker = threading.Thread(target=work)
    worker.start()
    started.wait()
    turns = 0
    while not done.is_set():
        turns += 1
    worker.join()
    assert sim.steps == 2 + n
    # Holding the GIL, the step would let this loop run only at its edges (one switch interval,
    # 5 ms); released, the loop runs along with it.
    assert turns > 0.2 * rate * timing["step"], (turns, rate, timing)


def test_scenes_a_simulation_refuses(source_dir, write_scene):
    with pytest.raises(balloon.InvalidInput, match="bodies"):
        balloon.Simulation(balloon.load_scene(os.path.join(source_dir, "scenes", "two_balloons.json")))
    high = balloon.load_scene(write_scene({"ambient": {"model": "standard_atmosphere"},
                                           "envelope": {"position": [0, 0, 200000]}}))
    with pytest.raises(balloon.OutOfModelRange, match="envelope.position") as e:
        balloon.Simulation(high)
    assert isinstance(e.value, balloon.InvalidInput)
