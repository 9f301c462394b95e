"""Gas keys group the cases that share a gas steady state; fingerprints detect changed cases."""

from __future__ import annotations

from aajet.config import load_case
from aajet.sweep import case_fingerprint, gas_key, load_sweep


def test_particle_settings_do_not_change_the_gas_key():
    base = load_case("quickstart")
    other = load_case(
        "quickstart",
        [
            'particles.mass_flow_rate="0.09 g/s"',
            'particles.diameter="20 um"',
            "particles.seed=7",
            'coupling.kernel="gaussian"',
            'run.end_time="0.8 ms"',
            'case.name="renamed"',
        ],
    )
    assert gas_key(other) == gas_key(base)
    assert case_fingerprint(other) != case_fingerprint(base)


def test_gas_and_mesh_settings_change_the_gas_key():
    base = gas_key(load_case("quickstart"))
    assert gas_key(load_case("quickstart", ["gas.inlet_total_pressure='0.43 MPa'"])) != base
    assert gas_key(load_case("quickstart", ["gas.flux='hllc'"])) != base
    assert gas_key(load_case("quickstart", ["mesh.nozzle_length='6 mm'"])) != base
    assert gas_key(load_case("quickstart")) == base  # deterministic


def test_fingerprint_ignores_the_results_folder():
    a = load_case("quickstart", ["output.directory='here'"])
    b = load_case("quickstart", ["output.directory='/elsewhere/there'"])
    assert case_fingerprint(a) == case_fingerprint(b)


def test_tiny_sweep_has_one_gas_key_per_pressure(tiny_sweep_file):
    spec = load_sweep(tiny_sweep_file)
    keys = [sc.gas_key for sc in spec.cases]
    assert keys[0] == keys[1] and keys[2] == keys[3] and keys[0] != keys[2]
