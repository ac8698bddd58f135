#!/usr/bin/python3
"""The CUSF burst calculator's estimate for a latex sounding balloon (issue 17): the yardstick that
balloon's own flights are set beside, computed from the calculator's published formulas and
constants (Cambridge University Spaceflight's burst calculator, A. Greig 2013; as read from a
Python port of it, burstcalc.py, whose formulas and constants are the calculator's).

Constants (the calculator's): air 1.2050 kg/m^3 at launch; helium 0.1786 and hydrogen 0.0899 kg/m^3;
an exponential atmosphere of scale height H = 7238.3 m; g = 9.80665 m/s^2.

The model: a sphere of launch volume V and radius r; the gross lift V (rho_a - rho_g) kg, the neck
lift that less the balloon's mass, the free lift F = g (V (rho_a - rho_g) - m_b - m_p) N; one
ascent rate all the way up, v = sqrt(F / (0.5 C_d rho_a pi r^2)), at the launch radius and air;
the volume grows as the air thins, V(z) = V e^(z/H), and the balloon bursts where it reaches the
burst diameter's volume V_b: z_b = -H ln(V / V_b), after z_b / v.

The fill, one of: a target ascent rate (r the positive root of the force balance
g (rho_a - rho_g) (4/3) pi r^3 - 0.5 v^2 C_d rho_a pi r^2 - (m_b + m_p) g = 0, which the calculator
solves in closed form and this in numpy.roots), a target burst altitude (V = V_b e^(-z_b/H)), or
a neck lift in kg (V = (neck + m_b) / (rho_a - rho_g)).

Usage: /usr/bin/python3 tools/cusf_calculator.py --list
       /usr/bin/python3 tools/cusf_calculator.py --balloon totex_ta800 --payload 1.0 --ascent-rate 5 [--gas hydrogen] [--json]
"""
import argparse
import csv
import json
import math
import sys
from pathlib import Path

import numpy

AIR_DENSITY = 1.2050  # kg/m^3
GAS_DENSITY = {"helium": 0.1786, "hydrogen": 0.0899}  # kg/m^3
SCALE_HEIGHT = 7238.3  # m
GRAVITY = 9.80665  # m/s^2
PRESETS = Path(__file__).resolve().parent.parent / "data" / "balloon_presets.csv"


class CalculatorError(ValueError):
    pass


def load_presets(path=PRESETS):
    """The balloon presets (data/balloon_presets.csv) by name: dicts with maker, mass_kg,
    burst_diameter_m, cd and calculator_name. Raises CalculatorError naming the file and line of a
    malformed row."""
    rows = {}
    with open(path, newline="") as f:
        lines = [(n, line) for n, line in enumerate(f, start=1) if line.strip() and not line.startswith("#")]
    reader = csv.DictReader(line for _, line in lines)
    for (n, _), row in zip(lines[1:], reader):
        try:
            p = {"maker": row["maker"], "mass_kg": float(row["mass_kg"]),
                 "burst_diameter_m": float(row["burst_diameter_m"]), "cd": float(row["cd"]),
                 "calculator_name": row["calculator_name"]}
        except (KeyError, TypeError, ValueError) as e:
            raise CalculatorError(f"{path}:{n}: a row needs name, maker, mass_kg, burst_diameter_m, cd and "
                                  f"calculator_name, with numbers where numbers go ({e})") from None
        if not (p["mass_kg"] > 0 and p["burst_diameter_m"] > 0 and p["cd"] > 0):
            raise CalculatorError(f"{path}:{n}: mass_kg, burst_diameter_m and cd must be > 0")
        if row["name"] in rows:
            raise CalculatorError(f"{path}:{n}: '{row['name']}' is listed twice")
        rows[row["name"]] = p
    return rows


def launch_radius_for_ascent_rate(rate, mass_kg, cd, gas_density):
    """The positive real root r of g (rho_a - rho_g) (4/3) pi r^3 - 0.5 rate^2 cd rho_a pi r^2 - mass g."""
    a = GRAVITY * (AIR_DENSITY - gas_density) * (4.0 / 3.0) * math.pi
    b = -0.5 * rate ** 2 * cd * AIR_DENSITY * math.pi
    d = -mass_kg * GRAVITY
    roots = [z.real for z in numpy.roots([a, b, 0.0, d]) if abs(z.imag) < 1e-9 * max(1.0, abs(z)) and z.real > 0]
    if not roots:
        raise CalculatorError("no launch radius gives that ascent rate")
    return max(roots)


def estimate(preset, payload_kg, ascent_rate=None, burst_altitude=None, neck_lift=None, gas="helium"):
    """The calculator's estimate for a preset (load_presets' dict), a payload (kg) and one fill:
    a target ascent rate (m/s), a target burst altitude (m) or a neck lift (kg). Returns a dict:
    launch_volume (m^3), launch_diameter (m), neck_lift (kg), free_lift (N), ascent_rate (m/s),
    burst_altitude (m), time_to_burst (s), burst_diameter (m), and the constants used."""
    if gas not in GAS_DENSITY:
        raise CalculatorError(f"gas must be one of {', '.join(GAS_DENSITY)}, not '{gas}'")
    if sum(x is not None for x in (ascent_rate, burst_altitude, neck_lift)) != 1:
        raise CalculatorError("give exactly one of ascent_rate, burst_altitude and neck_lift")
    rho_g = GAS_DENSITY[gas]
    m_b, cd = preset["mass_kg"], preset["cd"]
    burst_volume = 4.0 / 3.0 * math.pi * (preset["burst_diameter_m"] / 2) ** 3
    if ascent_rate is not None:
        if not ascent_rate > 0:
            raise CalculatorError("the ascent rate must be > 0")
        r = launch_radius_for_ascent_rate(ascent_rate, m_b + payload_kg, cd, rho_g)
        volume = 4.0 / 3.0 * math.pi * r ** 3
    elif burst_altitude is not None:
        volume = burst_volume * math.exp(-burst_altitude / SCALE_HEIGHT)
    else:
        volume = (neck_lift + m_b) / (AIR_DENSITY - rho_g)
    radius = (3 * volume / (4 * math.pi)) ** (1 / 3)
    gross = volume * (AIR_DENSITY - rho_g)
    free_lift = (gross - m_b - payload_kg) * GRAVITY
    if not free_lift > 0:
        raise CalculatorError(f"the fill lifts {gross:.3f} kg, not the balloon and payload's {m_b + payload_kg:.3f} kg")
    rate = math.sqrt(free_lift / (0.5 * cd * math.pi * radius ** 2 * AIR_DENSITY))
    altitude = -SCALE_HEIGHT * math.log(volume / burst_volume)
    return {"launch_volume": volume, "launch_diameter": 2 * radius, "neck_lift": gross - m_b,
            "free_lift": free_lift, "ascent_rate": rate, "burst_altitude": altitude,
            "time_to_burst": altitude / rate, "burst_diameter": preset["burst_diameter_m"],
            "constants": {"air_density": AIR_DENSITY, "gas_density": rho_g, "scale_height": SCALE_HEIGHT,
                          "gravity": GRAVITY}}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--list", action="store_true", help="print the presets and exit")
    ap.add_argument("--balloon", help="a preset's name (--list)")
    ap.add_argument("--payload", type=float, help="payload mass, kg")
    fill = ap.add_mutually_exclusive_group()
    fill.add_argument("--ascent-rate", type=float, help="target ascent rate, m/s")
    fill.add_argument("--burst-altitude", type=float, help="target burst altitude, m")
    fill.add_argument("--neck-lift", type=float, help="neck lift, kg")
    ap.add_argument("--gas", default="helium", choices=sorted(GAS_DENSITY))
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    presets = load_presets()
    if a.list:
        for name, p in presets.items():
            print(f"{name:14s} {p['maker']:16s} {p['mass_kg'] * 1000:5.0f} g  burst {p['burst_diameter_m']:5.2f} m  "
                  f"C_d {p['cd']:.2f}  (calculator: {p['calculator_name']})")
        return 0
    if a.balloon not in presets:
        ap.error(f"--balloon: '{a.balloon}' is not a preset; --list prints them")
    if a.payload is None or not a.payload >= 0:
        ap.error("--payload: give the payload's mass in kg (>= 0)")
    try:
        e = estimate(presets[a.balloon], a.payload, a.ascent_rate, a.burst_altitude, a.neck_lift, a.gas)
    except CalculatorError as err:
        ap.error(str(err))
    if a.json:
        print(json.dumps(e, indent=2, sort_keys=True))
    else:
        print(f"launch   {e['launch_volume']:.3f} m^3 ({e['launch_diameter']:.3f} m across), neck lift "
              f"{e['neck_lift'] * 1000:.0f} g, free lift {e['free_lift']:.2f} N\n"
              f"ascent   {e['ascent_rate']:.2f} m/s\n"
              f"burst    {e['burst_altitude']:.0f} m after {e['time_to_burst'] / 60:.1f} min, at {e['burst_diameter']:.2f} m")
    return 0


if __name__ == "__main__":
    sys.exit(main())
