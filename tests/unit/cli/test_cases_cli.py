"""``aajet cases`` lists every bundled case, and each of them is a valid case file."""

import json

import pytest

from aajet.cli import main
from aajet.config import load_case
from aajet.config.loader import bundled_case_names

PAPER_GRID = [f"zhu2021_p{p}_m{m}" for p in ("043", "060", "069") for m in ("002", "004", "009")]


def test_cases_lists_the_paper_set(capsys):
    assert main(["cases", "--json"]) == 0
    names = {row["name"] for row in json.loads(capsys.readouterr().out)["cases"]}
    expected = {"quickstart", "zhu2021_baseline", "zhu2021_baseline_unresolved",
                "zhu2021_nozzle_d036", "zhu2021_nozzle_d046", *PAPER_GRID}
    assert expected <= names


@pytest.mark.parametrize("name", bundled_case_names())
def test_bundled_case_is_valid_and_named_after_its_file(name):
    assert load_case(name).case.name == name


def test_operating_grid_values():
    """The grid cases carry the paper's pressures (gauge) and mass flow rates (§4.4)."""
    for name in PAPER_GRID:
        case = load_case(name)
        p = int(name[9:12]) / 100 * 1e6
        m = int(name[14:17]) / 100 * 1e-3
        assert case.gas.inlet_total_pressure_gauge == pytest.approx(p, rel=1e-12)
        assert case.particles.mass_flow_rate == pytest.approx(m, rel=1e-12)
    twin = load_case("zhu2021_baseline_unresolved")
    assert (twin.coupling.method, twin.coupling.kernel) == ("unresolved", "host_cell")


def test_cases_lists_the_bundled_sweeps(capsys):
    """``aajet cases`` names the sweeps too, with their base case and number of cases."""
    from aajet.sweep.spec import bundled_sweep_names, load_sweep

    assert main(["cases", "--json"]) == 0
    sweeps = {row["name"]: row for row in json.loads(capsys.readouterr().out)["sweeps"]}
    assert set(sweeps) == set(bundled_sweep_names())
    grid = sweeps["zhu2021_operating_grid"]
    assert (grid["base"], grid["cases"]) == ("zhu2021_baseline", 9)
    assert load_sweep(grid["path"]).name == "zhu2021_operating_grid"
    assert main(["cases"]) == 0
    text = capsys.readouterr().out
    assert "Sweeps" in text
    assert "quickstart_operating_grid" in text and "9 cases, base quickstart" in text
