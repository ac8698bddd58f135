"""tools/cusf_calculator.py (issue 17's yardstick) and data/balloon_presets.csv, against truths that
do not come from the code under test: the force balance at the solved launch radius, the three
fills as inverses of one another, the exponential atmosphere's burst altitude at e-fold volumes,
Newton's law for the free lift, and the presets' own consistency."""
import math
import os
import sys
from pathlib import Path

import pytest

ROOT = Path(os.environ.get("BALLOON_SOURCE_DIR", Path(__file__).resolve().parents[2]))
sys.path.insert(0, str(ROOT / "tools"))
import cusf_calculator as calc  # noqa: E402

PRESETS = calc.load_presets(ROOT / "data" / "balloon_presets.csv")


def test_the_presets_hold_the_issue_s_balloons_with_sane_values():
    for name in ["totex_ta800", "hwoyee_1200", "pawan_600"]:
        assert name in PRESETS
    assert len(PRESETS) >= 30
    for name, p in PRESETS.items():
        maker = name.split("_")[0]
        assert maker in {"totex", "hwoyee", "pawan"}
        # the name carries the mass in grams
        assert int(name.rsplit("_", 1)[1].lstrip("ta")) == round(p["mass_kg"] * 1000)
        assert 1.0 < p["burst_diameter_m"] < 15.0
        assert p["cd"] in (0.25, 0.30)
    # within a maker, heavier balloons burst wider
    for maker in ["totex", "hwoyee", "pawan"]:
        rows = sorted((p["mass_kg"], p["burst_diameter_m"]) for n, p in PRESETS.items() if n.startswith(maker))
        assert all(b[1] > a[1] for a, b in zip(rows, rows[1:]))


def test_a_malformed_preset_row_is_refused_naming_the_file_and_line(tmp_path):
    bad = tmp_path / "presets.csv"
    bad.write_text("# a comment\nname,maker,mass_kg,burst_diameter_m,cd,calculator_name\n"
                   "a,x,0.8,7.0,0.3,k800\nb,x,heavy,7.0,0.3,k800\n")
    with pytest.raises(calc.CalculatorError, match=r"presets.csv:4"):
        calc.load_presets(bad)
    bad.write_text("name,maker,mass_kg,burst_diameter_m,cd,calculator_name\na,x,0.8,7.0,0.3,k800\na,x,0.8,7.0,0.3,k800\n")
    with pytest.raises(calc.CalculatorError, match=r"listed twice"):
        calc.load_presets(bad)


@pytest.mark.parametrize("name,payload,rate,gas", [("totex_ta800", 1.0, 5.0, "helium"),
                                                  ("hwoyee_1200", 2.5, 4.0, "hydrogen"),
                                                  ("pawan_600", 0.3, 6.5, "helium")])
def test_the_launch_radius_balances_lift_weight_and_drag_at_the_target_rate(name, payload, rate, gas):
    p = PRESETS[name]
    e = calc.estimate(p, payload, ascent_rate=rate, gas=gas)
    r = e["launch_diameter"] / 2
    rho_g = calc.GAS_DENSITY[gas]
    # buoyancy less gas, balloon and payload weight equals the drag at the target rate
    lift = 9.80665 * (1.2050 - rho_g) * 4 / 3 * math.pi * r ** 3 - (p["mass_kg"] + payload) * 9.80665
    drag = 0.5 * 1.2050 * rate ** 2 * p["cd"] * math.pi * r ** 2
    assert lift == pytest.approx(drag, rel=1e-10)
    assert e["ascent_rate"] == pytest.approx(rate, rel=1e-10)
    # the free lift is that net force, and the time is the altitude at that rate
    assert e["free_lift"] == pytest.approx(lift, rel=1e-10)
    assert e["time_to_burst"] == pytest.approx(e["burst_altitude"] / rate, rel=1e-12)


def test_the_three_fills_are_inverses_of_one_another():
    p = PRESETS["totex_ta800"]
    by_rate = calc.estimate(p, 1.0, ascent_rate=5.0)
    by_altitude = calc.estimate(p, 1.0, burst_altitude=by_rate["burst_altitude"])
    by_neck = calc.estimate(p, 1.0, neck_lift=by_rate["neck_lift"])
    for other in (by_altitude, by_neck):
        assert other["ascent_rate"] == pytest.approx(5.0, rel=1e-9)
        assert other["launch_volume"] == pytest.approx(by_rate["launch_volume"], rel=1e-9)


def test_the_burst_altitude_follows_the_exponential_atmosphere():
    # a launch volume of V_burst / e^k bursts k scale heights up
    p = PRESETS["hwoyee_1200"]
    v_burst = 4 / 3 * math.pi * (p["burst_diameter_m"] / 2) ** 3
    for k in (1.0, 3.0, 4.5):
        neck = v_burst * math.exp(-k) * (1.2050 - 0.1786) - p["mass_kg"]
        e = calc.estimate(p, 0.5, neck_lift=neck)
        assert e["burst_altitude"] == pytest.approx(k * 7238.3, rel=1e-12)


def test_a_fill_that_cannot_lift_and_bad_arguments_are_refused():
    p = PRESETS["pawan_600"]
    with pytest.raises(calc.CalculatorError, match="lifts"):
        calc.estimate(p, 5.0, neck_lift=0.1)
    with pytest.raises(calc.CalculatorError, match="exactly one"):
        calc.estimate(p, 1.0, ascent_rate=5.0, neck_lift=1.0)
    with pytest.raises(calc.CalculatorError, match="gas must be"):
        calc.estimate(p, 1.0, ascent_rate=5.0, gas="neon")
    with pytest.raises(SystemExit):
        calc.main(["--balloon", "totex_ta801", "--payload", "1", "--ascent-rate", "5"])
