#!/usr/bin/python3
"""Renders the README's contact pictures: the last frame of scenes/bouquet.json, box_pour.json,
chain.json and pair_lift.json, drawn by the run itself (`output.render`), into docs/figures/.
Run from the project root after building: /usr/bin/python3 tools/contact_pictures.py
(about a minute)."""
import json
import shutil
import subprocess
import tempfile
from pathlib import Path

root = Path(__file__).resolve().parent.parent
for name in ["bouquet", "box_pour", "chain", "pair_lift"]:
    scene = json.loads((root / "scenes" / f"{name}.json").read_text())
    steps = round(scene["solver"]["duration"] / scene["solver"]["dt"])
    scene["output"] = {"frame_every": steps, "render": True, "series_every": 10}
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"{name}.json"
        path.write_text(json.dumps(scene))
        out = Path(tmp) / "out"
        subprocess.run([str(root / "build" / "balloon"), "simulate", str(path), "--out", str(out)], check=True,
                       stdout=subprocess.DEVNULL)
        last = sorted(out.glob("frame_*.png"))[-1]
        shutil.copy(last, root / "docs" / "figures" / f"{name}.png")
        print(f"docs/figures/{name}.png from {last.name}")
