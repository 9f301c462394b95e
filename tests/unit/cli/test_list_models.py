"""``aajet list-models``: every model key, with the names of the registries themselves."""

from __future__ import annotations

import json

from aajet.cli import EXIT_OK, main
from aajet.coupling.drag import DRAG_LAWS
from aajet.coupling.kernels import KERNELS
from aajet.gas.fluxes import FLUXES
from aajet.gas.limiters import LIMITERS


def test_json_lists_the_registered_names_and_defaults(capsys):
    assert main(["list-models", "--json"]) == EXIT_OK
    rows = {r["key"]: r for r in json.loads(capsys.readouterr().out)["models"]}
    # the registries (config value = registry key) and the listing agree
    assert set(rows["gas.flux"]["choices"]) == set(FLUXES)
    assert set(rows["gas.limiter"]["choices"]) == set(LIMITERS)
    assert set(rows["coupling.kernel"]["choices"]) == set(KERNELS)
    assert set(rows["coupling.drag"]["choices"]) == set(DRAG_LAWS)
    assert rows["coupling.drag"]["default"] == "di_felice"
    assert rows["coupling.kernel"]["default"] == "double_cosine"
    assert all(r["default"] in r["choices"] and r["help"] for r in rows.values())


def test_table_marks_the_default(capsys):
    assert main(["list-models"]) == EXIT_OK
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if x.startswith("gas.flux"))
    assert "ausm_plus_up*" in line and "hllc" in line and "hllc*" not in line
    assert out.rstrip().endswith("(* default)")
