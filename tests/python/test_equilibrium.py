"""balloon.equilibrium() against `balloon equilibrium --json`, and against SPEC's figures."""
import json
import math
import os

import pytest

import balloon


def cli_equilibrium(cli, out, *args):
    run = cli("equilibrium", *args, "--json", "--out", out)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout)


@pytest.mark.parametrize("scene", [None, "neo_hookean_inflation.json", "latex_inflation.json", "heart_foil.json"])
def test_equilibrium_equals_the_cli_json(cli, source_dir, tmp_path, scene):
    args = [] if scene is None else [os.path.join(source_dir, "scenes", scene)]
    expected = cli_equilibrium(cli, str(tmp_path / "cli"), *args)
    loaded = balloon.default_scene() if scene is None else balloon.load_scene(args[0])
    got = balloon.equilibrium(loaded)
    assert "output" not in got  # nothing written without out=
    output = expected.pop("output")
    assert got == expected
    assert os.path.basename(output) == "equilibrium.ply"


def test_equilibrium_out_writes_what_the_cli_writes(cli, tmp_path):
    expected = cli_equilibrium(cli, str(tmp_path / "cli"))
    out = tmp_path / "py"
    written = balloon.equilibrium(balloon.default_scene(), out=str(out))
    assert written["output"] == str(out / "equilibrium.ply") and os.path.getsize(written["output"]) > 0
    assert json.loads((out / "equilibrium.json").read_text()) == written
    assert (out / "equilibrium.ply").read_bytes() == (tmp_path / "cli" / "equilibrium.ply").read_bytes()
    assert expected.pop("output") == str(tmp_path / "cli" / "equilibrium.ply")
    written.pop("output")
    assert written == expected


def lattice_scene(fill_ratio):
    # SPEC's independent minimisation: uniform k = 350 N/m, R0 = 0.15 m, icosphere level 2, ambient
    # 101325 Pa, isothermal gas at fill_ratio x ambient (absolute) at the rest shape, no gravity.
    return balloon.default_scene().with_changes({
        "envelope": {"mesh": "icosphere:2", "radius": 0.15},
        "material": {"k": 350.0},
        "ambient": {"model": "constant", "pressure": 101325.0},
        "gas": {"law": "isothermal", "inflow": 0.0, "fill": {"overpressure": (fill_ratio - 1) * 101325.0}},
        "world": {"gravity": [0, 0, 0], "buoyancy": False},
    })


@pytest.mark.parametrize("ratio,stretch,gauge", [(2.0, 1.2545, 1328.8), (8.0, 1.9866, 2057.8)])
def test_spring_lattice_matches_spec(ratio, stretch, gauge):
    r = balloon.equilibrium(lattice_scene(ratio))
    assert r["converged"] is True
    assert r["stretch"] == pytest.approx(stretch, abs=1e-4)
    assert r["gauge"] == pytest.approx(gauge, abs=0.1)
    assert r["stretch"] == pytest.approx((r["volume"] / r["rest_volume"]) ** (1 / 3), rel=1e-12)
    # the ideal lattice law 2 sqrt(3) k (lambda - 1) / (R0 lambda^2), written here
    lam = r["stretch"]
    assert r["analytic_gauge"] == pytest.approx(2 * math.sqrt(3) * 350 * (lam - 1) / (0.15 * lam**2), rel=1e-12)
    assert r["material"] == {"model": "springs", "k": 350.0}
    assert r["vertices"] == 162 and r["rest_radius_from"] == "icosphere"


def test_neo_hookean_follows_the_thin_sphere_law(source_dir):
    scene = balloon.load_scene(os.path.join(source_dir, "scenes", "neo_hookean_inflation.json"))
    r = balloon.equilibrium(scene)
    m = r["material"]
    mu, h0, r0, lam = m["shear_modulus"], m["thickness"], r["rest_radius"], r["stretch"]
    law = 2 * mu * h0 / r0 * (1 / lam - lam**-7)  # SPEC: thin neo-Hookean sphere
    assert r["analytic_gauge"] == pytest.approx(law, rel=1e-12)
    assert r["gauge"] == pytest.approx(law, rel=0.02)  # level 4's discretisation


def test_no_equilibrium_raises_solver_diverged_as_the_cli_says(cli, source_dir, tmp_path, write_scene):
    # Gent's rubber (the latex preset) stiffens without bound toward its limit: Newton finds no
    # stretch that holds 5e11 Pa of fill (on icosphere level 1, to fail fast).
    path = write_scene({"envelope": {"mesh": "icosphere:1"}, "material": {"model": "latex"},
                        "gas": {"inflow": 0, "fill": {"overpressure": 5e11}}})
    run = cli("equilibrium", path, "--json", "--out", str(tmp_path / "cli"))
    assert run.returncode == 3 and run.stdout == ""
    with pytest.raises(balloon.SolverDiverged) as e:
        balloon.equilibrium(balloon.load_scene(path))
    assert run.stderr == f"balloon: {e.value}\n"
    assert isinstance(e.value, balloon.Error) and isinstance(e.value, RuntimeError)


def test_equilibrium_errors(source_dir, tmp_path):
    with pytest.raises(balloon.InvalidInput, match="bodies"):
        balloon.equilibrium(balloon.load_scene(os.path.join(source_dir, "scenes", "two_balloons.json")))
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(balloon.IoError, match="output directory"):
        balloon.equilibrium(lattice_scene(2.0), out=str(blocker / "sub"))
