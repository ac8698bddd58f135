#!/usr/bin/python3
"""Writes the contact scenes scenes/bouquet.json, box_pour.json, chain.json and pair_lift.json (issue 14).

bouquet: seven helium party balloons on strings of 0.9-1.3 m tied to one anchor, in a gusting
wind; box_pour: six air-filled balloons dropped into an open box; chain: three helium balloons
one above the other, each tied by a string to the top of the one below, the lowest to an anchor
on the ground, in a wind; pair_lift: two helium balloons lifting one payload on two strings (a
payload held by two bodies). Run from the project root:
    /usr/bin/python3 tools/make_contact_scenes.py
"""
import json
import math

def balloon(name, position, level=2, mass=0.004, fill=300.0, molar_mass=0.0040026, k=300.0):
    return {
        "name": name,
        "envelope": {"mesh": "icosphere:%d" % level, "radius": 0.15, "mass": mass, "position": position},
        "material": {"k": k, "edge_damping": 0.02, "air_damping": 0.5},
        "gas": {"inflow": 0, "molar_mass": molar_mass, "fill": {"overpressure": fill}},
    }

def bouquet():
    bodies, tethers = [], []
    for i in range(7):
        # one in the middle, six around it, strings of different lengths
        if i == 0:
            x, y = 0.0, 0.0
        else:
            a = 2 * math.pi * (i - 1) / 6
            x, y = 0.34 * math.cos(a), 0.34 * math.sin(a)
        length = 0.9 + 0.4 * (i % 3) / 2
        z = math.sqrt(max(length ** 2 - x ** 2 - y ** 2, 0.25)) + 0.15
        bodies.append(balloon("balloon %d" % i, [round(x, 4), round(y, 4), round(z, 4)]))
        tethers.append({"name": "string %d" % i, "body": i, "attach": "bottom", "to": {"anchor": [0, 0, 0]},
                        "length": round(length, 3), "stiffness": 200})
    return {
        "name": "a bouquet of seven balloons on one anchor in a gusting wind",
        "bodies": bodies,
        "tethers": tethers,
        "world": {"wind": [1.0, 0, 0], "gust": [1.5, 0.8, 0], "gust_period": 2.0},
        "contact": {"body_friction": 0.2},
        "solver": {"integrator": "implicit_euler", "dt": 0.01, "duration": 6},
        "output": {"frame_every": 50, "series_every": 10},
    }

def box_pour():
    bodies = []
    spots = [(-0.17, -0.17), (0.17, -0.17), (-0.17, 0.17), (0.17, 0.17), (0.0, 0.0), (0.05, -0.05)]
    for i, (x, y) in enumerate(spots):
        z = 0.75 + 0.34 * (i // 4) + (0.34 if i == 5 else 0.0)
        bodies.append(balloon("balloon %d" % i, [x, y, round(z, 3)], mass=0.05, molar_mass=0.028965, fill=500.0, k=600.0))
    return {
        "name": "six balloons poured into an open box",
        "bodies": bodies,
        "colliders": [{"name": "box", "box": {"min": [-0.4, -0.4, 0.0], "max": [0.4, 0.4, 0.6], "open_top": True},
                       "friction": 0.3}],
        "contact": {"body_friction": 0.3},
        "solver": {"integrator": "implicit_euler", "dt": 0.01, "duration": 5},
        "output": {"frame_every": 25, "series_every": 5},
    }

def chain():
    bodies, tethers = [], []
    for i in range(3):
        bodies.append(balloon("balloon %d" % i, [0.0, 0.0, round(0.95 + 0.6 * i, 3)]))
    tethers.append({"name": "to the ground", "body": 0, "attach": "bottom", "to": {"anchor": [0, 0, 0]},
                    "length": 0.8, "stiffness": 200})
    for i in (1, 2):
        # strings between bodies, with mass: 0.5 g on 3 segments
        tethers.append({"name": "%d to %d" % (i, i - 1), "body": i, "attach": "bottom",
                        "to": {"body": i - 1, "attach": "top"}, "length": 0.3, "mass": 0.0005, "segments": 3,
                        "stiffness": 200})
    return {
        "name": "three balloons in a chain on one anchor in a wind",
        "bodies": bodies,
        "tethers": tethers,
        "world": {"wind": [1.5, 0, 0]},
        "contact": {"body_friction": 0.2},
        "solver": {"integrator": "implicit_euler", "dt": 0.01, "duration": 4},
        "output": {"frame_every": 50, "series_every": 10},
    }

def pair_lift():
    bodies = [balloon("balloon %d" % i, [x, 0.0, 1.0]) for i, x in enumerate((-0.2, 0.2))]
    card = [0.0, 0.0, 0.2]
    tethers = []
    for i, x in enumerate((-0.2, 0.2)):
        # from the balloon's bottom (about 0.15 m under its centre) to the card, just taut
        length = round(math.sqrt(x ** 2 + (1.0 - 0.15 - card[2]) ** 2), 3)
        tethers.append({"name": "string %d" % i, "body": i, "attach": "bottom", "to": {"payload": 0},
                        "length": length, "stiffness": 200})
    return {
        "name": "two balloons lifting one card",
        "bodies": bodies,
        "payloads": [{"name": "card", "mass": 0.005, "cd": 1.2, "area": 0.02, "position": card}],
        "tethers": tethers,
        "world": {"wind": [0.5, 0, 0]},
        "contact": {"body_friction": 0.2},
        "solver": {"integrator": "implicit_euler", "dt": 0.01, "duration": 3},
        "output": {"frame_every": 50, "series_every": 10},
    }

for name, scene in [("bouquet", bouquet()), ("box_pour", box_pour()), ("chain", chain()), ("pair_lift", pair_lift())]:
    with open("scenes/%s.json" % name, "w") as f:
        json.dump(scene, f, indent=2)
        f.write("\n")
    print("wrote scenes/%s.json" % name)
