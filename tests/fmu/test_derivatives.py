"""Directional and adjoint derivatives of the FMUs (docs/fmu.md
"Derivatives"): the exact tension Jacobian against central differences of the unit
itself, at an interior optimum and at an active bound, and against `pose --json`."""

import json
import subprocess
import sys

import pytest

from conftest import CLI
from test_contract import get_real, set_real, slave
from conftest import vrs

KNOWNS = ["x", "y", "z", "vy", "ax", "az", "fex", "fez"]
EXACT = ["T1", "T2", "T3", "T4", "TB1", "TB3", "H2", "H4", "pose_x"]
BY_DIFFERENCES = ["omega_s", "omega_d", "L1", "sag2"]
# Central differences of the unit: truncation and rounding leave about 1e-8 relative;
# the exact rows must agree with them to 1e-6 relative.
RELATIVE = 1e-6


def inputs_mode(unzipped, version, model_exchange, parameters=None):
    fmu, md, log = slave(unzipped, version, model_exchange=model_exchange)
    if version == 2:
        fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    (fmu.setInteger if version == 2 else fmu.setInt32)(vrs(md, "trajectory_source"), [0])
    for name, value in (parameters or {}).items():
        set_real(fmu, version, vrs(md, name), [value])
    # A side force, so that no derivative vanishes by symmetry.
    set_real(fmu, version, vrs(md, "fex", "fez"), [4.0, -3.0])
    fmu.exitInitializationMode()
    return fmu, md, log


def directional(fmu, version, unknowns, knowns, seed):
    if version == 2:
        return fmu.getDirectionalDerivative(unknowns, knowns, seed)
    return fmu.getDirectionalDerivative(unknowns, knowns, seed)


def differences(fmu, version, md, unknowns, known):
    [ref] = vrs(md, known)
    [value] = get_real(fmu, version, [ref])
    step = 1e-5 * max(1.0, abs(value))
    set_real(fmu, version, [ref], [value + step])
    plus = get_real(fmu, version, unknowns)
    set_real(fmu, version, [ref], [value - step])
    minus = get_real(fmu, version, unknowns)
    set_real(fmu, version, [ref], [value])
    derivatives = [(p - m) / (2 * step) for p, m in zip(plus, minus)]
    # Each output is rounded (and the solver's warm start moves its last bits): the
    # differences cannot resolve less than a few ulp of the output over 2 step.
    round_off = [4 * sys.float_info.epsilon * max(abs(p), abs(m)) / (2 * step) for p, m in zip(plus, minus)]
    return derivatives, round_off


def assert_jacobian_matches_differences(fmu, version, md, names, relative):
    unknowns = vrs(md, *names)
    for known in KNOWNS:
        [ref] = vrs(md, known)
        exact = directional(fmu, version, unknowns, [ref], [1.0])
        approx, round_off = differences(fmu, version, md, unknowns, known)
        scale = max(1e-3, max(abs(e) for e in exact))
        for name, e, a, r in zip(names, exact, approx, round_off):
            assert abs(e - a) <= relative * scale + r, f"d{name}/d{known}: FMU {e} differences {a}"


@pytest.mark.parametrize("version,model_exchange", [(2, False), (2, True), (3, False), (3, True)])
def test_directional_derivatives_match_central_differences(unzipped, version, model_exchange):
    fmu, md, _ = inputs_mode(unzipped, version, model_exchange)
    assert_jacobian_matches_differences(fmu, version, md, EXACT, RELATIVE)
    # The outputs differentiated numerically by the unit itself agree more loosely.
    assert_jacobian_matches_differences(fmu, version, md, BY_DIFFERENCES, 1e-4)
    # Tensions do not depend on the velocity: exactly 0.
    assert directional(fmu, version, vrs(md, "T1", "T2"), vrs(md, "vy"), [1.0]) == [0.0, 0.0]
    fmu.freeInstance()


def test_adjoint_is_the_transpose(unzipped):
    fmu, md, _ = inputs_mode(unzipped, 3, False)
    unknowns, knowns = vrs(md, "T1", "T2", "T3", "T4"), vrs(md, "x", "y", "z")
    rows = [directional(fmu, 3, unknowns, knowns, [float(k == j) for k in range(3)]) for j in range(3)]
    for u in range(4):
        seed = [float(i == u) for i in range(4)]
        # fmpy's default length is that of the unknowns; the adjoint has one per known.
        adjoint = fmu.getAdjointDerivative(unknowns, knowns, seed, nSensitivity=len(knowns))
        assert adjoint == pytest.approx([rows[j][u] for j in range(3)], rel=1e-14, abs=1e-14)
    fmu.freeInstance()


def test_at_an_active_lower_bound_the_pinned_tension_does_not_move(unzipped):
    # T_min just above the optimum's smallest tension (cable 3, about 447 N): the
    # bound is active, the derivative is that of the active branch (docs/fmu.md).
    fmu, md, _ = inputs_mode(unzipped, 2, False, {"T_min": 460.0})
    [t3] = get_real(fmu, 2, vrs(md, "T3"))
    assert t3 == pytest.approx(460.0, rel=1e-9)
    for known in KNOWNS:
        [d] = directional(fmu, 2, vrs(md, "T3"), vrs(md, known), [1.0])
        assert abs(d) < 1e-9, (known, d)
    assert_jacobian_matches_differences(fmu, 2, md, EXACT, RELATIVE)
    fmu.freeInstance()


def test_pose_json_has_the_same_jacobian(unzipped):
    fmu, md, _ = inputs_mode(unzipped, 3, False)
    pose = dict(zip(["x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "fex", "fey", "fez"],
                    get_real(fmu, 3, vrs(md, "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "fex", "fey", "fez"))))
    args = [a for name, value in pose.items() for a in (f"--{name}", repr(value))]
    run = subprocess.run([str(CLI), "pose", *args, "--json"], check=True, capture_output=True, text=True)
    jacobian = json.loads(run.stdout)["sensitivity"]["tension_effector"]
    parameters = ["x", "y", "z", "ax", "ay", "az", "fex", "fey", "fez"]
    for k, known in enumerate(parameters):
        fmu_column = directional(fmu, 3, vrs(md, "T1", "T2", "T3", "T4"), vrs(md, known), [1.0])
        cli_column = [jacobian[i][k] for i in range(4)]
        assert fmu_column == pytest.approx(cli_column, rel=1e-9, abs=1e-9), known
    fmu.freeInstance()


def test_spiral_mode_outputs_do_not_depend_on_the_inputs(unzipped):
    fmu, md, _ = slave(unzipped, 2)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    assert fmu.getDirectionalDerivative(vrs(md, "T1", "omega_d"), vrs(md, "x"), [1.0]) == [0.0, 0.0]
    fmu.freeInstance()
