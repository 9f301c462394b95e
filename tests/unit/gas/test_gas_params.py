"""GasParams: validation and the mapping from the config layer's ``[gas]`` section."""

import dataclasses

import pytest

from aajet.gas import GasParams
from aajet.gas.params import DEFAULT_BOUNDARY_CONDITIONS


def test_from_default_case():
    from aajet.config import Case

    case = Case()
    params = GasParams.from_config(case)
    gas = case.gas
    assert params.inlet_total_pressure == pytest.approx(gas.inlet_total_pressure_absolute)
    assert params.inlet_total_pressure == pytest.approx(0.60e6 + 101325.0)
    assert params.inlet_length_scale == pytest.approx(0.07 * case.mesh.nozzle_diameter)
    for name in ("flux", "reconstruction", "limiter", "turbulence", "pressure_term",
                 "time_integration", "cfl", "steady_cfl", "steady_tolerance", "gamma",
                 "gas_constant", "prandtl", "turbulent_prandtl"):  # fmt: skip
        assert getattr(params, name) == getattr(gas, name)


def test_from_config_absolute_pressure_and_overrides():
    from aajet.config import Case

    case = Case()
    gas = dataclasses.replace(case.gas, inlet_total_pressure=5e5, pressure_reference="absolute")
    case = dataclasses.replace(case, gas=gas)
    params = GasParams.from_config(case, {"free_jet_side": "pressure_outlet"}, cfl=0.5)
    assert params.inlet_total_pressure == 5e5
    assert params.cfl == 0.5
    assert params.boundary_condition_of("free_jet_side", "opening") == "pressure_outlet"
    assert params.boundary_condition_of("exit_wall", "wall") == "wall"


def test_patch_type_mapping():
    assert DEFAULT_BOUNDARY_CONDITIONS == {
        "inlet": "total_pressure_inlet", "outlet": "pressure_outlet", "opening": "opening",
        "wall": "wall", "symmetry": "slip",
    }  # fmt: skip


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("flux", "roe", "known: ausm_plus_up, hllc, rusanov"),
        ("turbulence", "sst", "known: laminar, k_epsilon"),
        ("limiter", "minmod", "known: venkatakrishnan, none"),
        ("pressure_term", "model_c", "known: model_b, model_a"),
        ("time_integration", "euler", "known: ssp_rk3, ssp_rk2"),
        ("boundary_conditions", (("inlet", "farfield"),), "unknown boundary condition"),
    ],
)
def test_unknown_names_fail_listing_known_ones(field, value, message):
    with pytest.raises(ValueError, match=message):
        GasParams(**{field: value})


def test_derived():
    p = GasParams()
    assert p.cp == pytest.approx(1.4 * 287.05 / 0.4)
    assert p.turbulent and not GasParams(turbulence="laminar").turbulent
    assert not GasParams(viscous=False).turbulent
    assert p.floors == pytest.approx((1e-6 * 101325.0 / (287.05 * 293.15), 0.101325))
