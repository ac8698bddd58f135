#!/usr/bin/python3
"""Run a scene for a short time and plot the envelope's volume against time (PNG, matplotlib Agg).

Usage (from a build, see docs/python.md):
    PYTHONPATH=build/python /usr/bin/python3 examples/python/plot_volume.py [SCENE.json]
        [--duration SECONDS] [--out volume.png]

Without a scene it runs the built-in default scene (the party balloon filled by a steady inflow).
It stops at --duration (default: 0.5 s, or the scene's own duration if shorter) or at the pop.
"""
import argparse
import math
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402

import balloon  # noqa: E402


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene", nargs="?", help="scene file (JSON; default: the built-in default scene)")
    parser.add_argument("--duration", type=float, default=0.5, help="simulated time, s (default 0.5)")
    parser.add_argument("--out", default="volume.png", help="PNG to write (default volume.png)")
    args = parser.parse_args(argv)

    scene = balloon.load_scene(args.scene) if args.scene else balloon.default_scene()
    sim = balloon.Simulation(scene)  # (a scene with solver.tolerance gets its model chosen here)
    # the steps `balloon simulate` would take, cut at --duration
    total = min(sim.total_steps, math.ceil(args.duration / sim.scene.dt - 1e-9))
    every = max(1, sim.scene.series_every)
    times, volumes = [sim.time], [sim.diagnostics()["volume"] * 1e3]  # litres
    while sim.steps < total:
        if sim.step(min(every, total - sim.steps)) == 0:
            break  # popped (solver.after_pop "stop")
        d = sim.diagnostics()
        times.append(d["time"])
        volumes.append(d["volume"] * 1e3)

    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=100)
    ax.plot(times, volumes, lw=2)
    if sim.popped:
        pop = sim.pop_event
        ax.axvline(pop["time"], color="tab:red", ls="--", label=f"pop at {pop['time']:.3f} s")
        ax.legend()
    ax.set_xlabel("time (s)")
    ax.set_ylabel("volume (L)")
    ax.set_title(f"{scene.name}: {sim.scene.mesh}, {sim.scene.integrator} dt {sim.scene.dt:g} s")
    ax.grid(True, alpha=0.4)
    fig.tight_layout()
    fig.savefig(args.out)
    print(f"{args.out}: {len(times)} points, {times[-1]:.3f} s, volume {volumes[0]:.4g} -> {volumes[-1]:.4g} L")
    return 0


if __name__ == "__main__":
    sys.exit(main())
