#!/usr/bin/python3
"""VTU and PC2 frames against independent readers: meshio (Debian's python3-meshio) and numpy.

Usage: vtu_meshio_test.py /path/to/balloon

The same scenes run with output.frame_format "ply", "vtu" and "pc2". For every frame listed in
frames.pvd (parsed as XML), meshio must read the .vtu and find the PLY frame's positions (exactly:
both are doubles) and triangles, the strain and body the PLY frame carries, the time of
summary.json's frame_times (pvd timestep and the TimeValue field), and velocities equal to the
positions' finite differences (frame_every 1 with implicit Euler: x_k = x_{k-1} + dt v_k). The PC2
file, parsed with numpy from its documented layout, must hold every PLY frame (float32) and
envelope.obj the first. A one-body scene and a scene with two bodies.
"""
import json
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import meshio
import numpy as np

failures = []


def check(name, ok, detail=""):
    print(("ok   " if ok else "FAIL ") + name + ("" if ok else ": " + detail))
    if not ok:
        failures.append(name)


def run(balloon, scene, out):
    path = out + ".json"
    with open(path, "w") as f:
        json.dump(scene, f)
    subprocess.run([balloon, "simulate", path, "--quiet", "--out", out], check=True)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def read_pc2(path):
    raw = open(path, "rb").read()
    head = np.frombuffer(raw[:32], dtype=np.dtype([("magic", "S12"), ("version", "<i4"), ("points", "<i4"),
                                                    ("start", "<f4"), ("rate", "<f4"), ("samples", "<i4")]))[0]
    data = np.frombuffer(raw[32:], dtype="<f4")
    return head, data


def compare(balloon, tmp, label, scene, dt, bodies):
    runs = {}
    for fmt in ("ply", "vtu", "pc2"):
        s = dict(scene)
        s["output"] = dict(scene["output"], frame_format=fmt)
        runs[fmt] = run(balloon, s, os.path.join(tmp, label + "_" + fmt))
    times = runs["ply"]["frame_times"]
    n = runs["ply"]["frames"]
    check(f"{label}: same frames in every format", all(runs[f]["frame_times"] == times for f in runs) and n > 2,
          str([runs[f]["frames"] for f in runs]))

    # frames.pvd: a ParaView collection of every frame with its time
    vtu_dir = os.path.join(tmp, label + "_vtu")
    root = ET.parse(os.path.join(vtu_dir, "frames.pvd")).getroot()
    sets = root.find("Collection").findall("DataSet")
    check(f"{label}: pvd is a Collection", root.get("type") == "Collection")
    check(f"{label}: pvd lists every frame", [d.get("file") for d in sets] == [f"frame_{k:06d}.vtu" for k in range(n)])
    check(f"{label}: pvd times are the frames'", [float(d.get("timestep")) for d in sets] == times)

    ply_dir = os.path.join(tmp, label + "_ply")
    previous = None
    worst_v, compared, fastest = 0.0, 0, 0.0
    for k in range(n):
        p = meshio.read(os.path.join(ply_dir, f"frame_{k:06d}.ply"))
        v = meshio.read(os.path.join(vtu_dir, sets[k].get("file")))
        tag = f"{label} frame {k}"
        check(tag + ": positions", v.points.dtype == np.float64 and np.array_equal(v.points, p.points))
        tri_v, tri_p = v.cells_dict.get("triangle"), p.cells_dict.get("triangle")
        check(tag + ": triangles", tri_v is not None and np.array_equal(tri_v, tri_p) and len(v.cells) == 1)
        check(tag + ": strain", np.array_equal(v.point_data["strain"], p.point_data["strain"]))
        if bodies:
            check(tag + ": body", np.array_equal(v.point_data["body"], p.point_data["body"]))
        else:
            check(tag + ": body 0", np.all(v.point_data["body"] == 0) and v.point_data["body"].shape == (len(v.points),))
        check(tag + ": TimeValue", float(v.field_data["TimeValue"][0]) == times[k])
        vel = v.point_data["velocity"]
        check(tag + ": velocity shape", vel.shape == (len(v.points), 3))
        fastest = max(fastest, float(np.abs(vel).max()))
        if previous is not None and abs(times[k] - times[k - 1] - dt) < 1e-12:
            worst_v = max(worst_v, float(np.abs(vel - (v.points - previous) / dt).max()))
            compared += 1
        previous = v.points
    check(f"{label}: velocity = finite difference of positions over {compared} steps (worst {worst_v:.2e} m/s)",
          compared == n - 1 and worst_v < 1e-7 and fastest > 1e-3, f"worst {worst_v}, fastest {fastest}")

    # frames.pc2 (Blender's Mesh Cache): every frame as float32, and envelope.obj the first
    pc2_dir = os.path.join(tmp, label + "_pc2")
    head, data = read_pc2(os.path.join(pc2_dir, "frames.pc2"))
    first = meshio.read(os.path.join(ply_dir, "frame_000000.ply"))
    npts = len(first.points)
    check(f"{label}: pc2 header", head["magic"] == b"POINTCACHE2" and head["version"] == 1 and head["points"] == npts
          and head["samples"] == n and head["start"] == 0 and head["rate"] == 1, str(head))
    check(f"{label}: pc2 size", data.size == n * npts * 3)
    samples = data.reshape(n, npts, 3)
    worst = max(float(np.abs(samples[k] - meshio.read(os.path.join(ply_dir, f"frame_{k:06d}.ply")).points).max())
                for k in range(n))
    check(f"{label}: pc2 samples = PLY frames (worst {worst:.1e} m)", worst < 5e-7)
    obj = meshio.read(os.path.join(pc2_dir, "envelope.obj"))
    check(f"{label}: envelope.obj = first frame", np.array_equal(obj.points, first.points)
          and np.array_equal(obj.cells_dict["triangle"], first.cells_dict["triangle"]))


def main():
    balloon = sys.argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        one = {"envelope": {"mesh": "icosphere:2", "position": [0, 0, 1]}, "gas": {"inflow": 2},
               "solver": {"dt": 0.004, "duration": 0.06}, "output": {"frame_every": 1}}
        compare(balloon, tmp, "one", one, 0.004, bodies=False)
        two = {"bodies": [{"name": "a", "envelope": {"mesh": "icosphere:1", "position": [-0.5, 0, 0]},
                           "gas": {"inflow": 0, "fill": {"overpressure": 800}}},
                          {"name": "b", "envelope": {"mesh": "icosphere:2", "position": [0.5, 0, 0]},
                           "gas": {"inflow": 0, "fill": {"overpressure": 1500}}}],
               "solver": {"dt": 0.004, "duration": 0.04}, "output": {"frame_every": 1}}
        compare(balloon, tmp, "two", two, 0.004, bodies=True)
    if failures:
        print(f"{len(failures)} checks failed")
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
