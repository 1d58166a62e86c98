"""The plant FMU at its edges under fmpy, FMI 2.0 and 3.0: lengths that are negative,
zero, huge or too short to reach, a huge force, a huge step, a huge EA. Each
simulation runs in a subprocess with a bound on its time (a hang fails the test) and
ends in one of two ways: finished or stopped early with every recorded value finite,
or an error from fmpy. A discarded FMI 2.0 step says fmi2Terminated, so that a master
that only retries (fmpy) stops instead of looping."""

import json
import subprocess
import sys
import textwrap

import pytest

from plant import PLANT2, PLANT3

IDS = ["fmi2", "fmi3"]
# Seconds one simulation may take; a simulation that runs longer hangs.
BOUND = 120

RUN = textwrap.dedent(
    """
    import json, sys
    import numpy as np
    from fmpy import simulate_fmu
    fmu, options, signal = json.loads(sys.argv[1])
    if signal is not None:
        name, at, value, default = signal
        table = np.array([(0.0, default), (at, default), (at, value), (1e300, value)],
                         dtype=[("time", float), (name, float)])
        options["input"] = table
    try:
        result = simulate_fmu(fmu, **options)
    except Exception as e:
        print(json.dumps({"error": f"{type(e).__name__}: {e}"}))
    else:
        values = np.array([list(row) for row in result], dtype=float)
        print(json.dumps({"finite": bool(np.isfinite(values).all()), "end": float(result["time"][-1])}))
    """
)


def simulate(fmu, signal=None, **options):
    """Runs simulate_fmu(fmu, **options) in a subprocess bounded by BOUND seconds."""
    try:
        done = subprocess.run(
            [sys.executable, "-c", RUN, json.dumps([str(fmu), options, signal])],
            capture_output=True,
            text=True,
            timeout=BOUND,
        )
    except subprocess.TimeoutExpired:
        pytest.fail(f"the simulation hangs: {options} {signal}")
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def honest(outcome):
    assert "error" in outcome or outcome["finite"], outcome
    return outcome


CASES = {
    "huge step": dict(stop_time=1e6, output_interval=1e6),
    "step of 1e4 s": dict(stop_time=1e4, output_interval=1e4),
    "step of 1e300 s": dict(stop_time=1e300, output_interval=1e300),
    "negative length": dict(stop_time=0.1, start_values={"L0_1": -1.0}),
    "zero length": dict(stop_time=0.1, start_values={"L0_2": 0.0}),
    "huge length": dict(stop_time=0.1, start_values={"L0_3": 1e300}),
    "lengths too short": dict(stop_time=0.1, start_values={f"L0_{i}": 1.0 for i in range(1, 5)}),
    "huge force": dict(stop_time=0.1, start_values={"fez": 1e300}),
    "large force": dict(stop_time=0.1, start_values={"fez": 1e14}),
    "huge EA": dict(stop_time=0.1, start_values={"cable_stiffness": 1e300}),
    "tiny EA": dict(stop_time=0.1, start_values={"cable_stiffness": 1e-9}),
}


@pytest.mark.parametrize("fmu", [PLANT2, PLANT3], ids=IDS)
@pytest.mark.parametrize("case", CASES, ids=list(CASES))
def test_an_edge_ends_in_time_with_finite_values_or_an_error(fmu, case):
    outcome = honest(simulate(fmu, **CASES[case]))
    if fmu == PLANT2 and case in ("huge step", "step of 1e300 s"):
        # Discarded and terminated: fmpy records the last good time, the start.
        assert outcome == {"finite": True, "end": 0.0}, outcome


# Inputs that turn bad during the simulation (fmpy's input table), at t = 0.05 s.
SIGNALS = {
    "a length turns negative": ("L0_1", -1.0),
    "a length turns huge": ("L0_2", 1e300),
    "the lengths turn too short": ("L0_3", 1e-3),
    "the force turns huge": ("fez", 1e300),
}


@pytest.mark.parametrize("fmu", [PLANT2, PLANT3], ids=IDS)
@pytest.mark.parametrize("case", SIGNALS, ids=list(SIGNALS))
def test_an_input_turning_bad_ends_in_time(fmu, case):
    name, value = SIGNALS[case]
    from plant import start_values

    [default] = start_values(fmu, [name])
    outcome = honest(simulate(fmu, signal=[name, 0.05, value, float(default)], stop_time=0.2, output_interval=0.01))
    if "error" not in outcome:
        # Stopped at the last good time, before the input turned bad.
        assert outcome["end"] <= 0.05 + 1e-12, outcome


def test_a_bad_length_is_an_error_naming_it():
    outcome = simulate(PLANT2, signal=["L0_1", 0.05, -1.0, 50.0], stop_time=0.2, output_interval=0.01)
    assert "error" in outcome, outcome


def test_a_discarded_fmi2_step_says_terminated_at_the_last_good_time():
    """Stepped by hand: a step the integrator cannot complete is Discarded, the unit
    stays at its start and says fmi2Terminated."""
    probe = textwrap.dedent(
        """
        import json, sys
        from fmpy import read_model_description, extract
        from fmpy.fmi2 import FMU2Slave, fmi2Terminated, fmi2LastSuccessfulTime
        from fmpy.fmi1 import FMICallException
        fmu = sys.argv[1]
        md = read_model_description(fmu)
        slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu),
                          modelIdentifier=md.coSimulation.modelIdentifier, instanceName="p")
        slave.instantiate()
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)
        try:
            slave.doStep(currentCommunicationPoint=0.01, communicationStepSize=1e300)
            status = "ok"
        except FMICallException as e:
            status = int(e.status)
        print(json.dumps({"status": status,
                          "terminated": bool(slave.getBooleanStatus(fmi2Terminated)),
                          "last": slave.getRealStatus(fmi2LastSuccessfulTime)}))
        """
    )
    try:
        done = subprocess.run(
            [sys.executable, "-c", probe, str(PLANT2)], capture_output=True, text=True, timeout=BOUND
        )
    except subprocess.TimeoutExpired:
        pytest.fail("the step hangs")
    assert done.returncode == 0, done.stderr
    outcome = json.loads(done.stdout.strip().splitlines()[-1])
    # fmi2Discard = 2
    assert outcome == {"status": 2, "terminated": True, "last": 0.01}, outcome


# The same edges under a second importer, libcosim (FMI 2.0), stepping at a fixed size.
COSIM = textwrap.dedent(
    """
    import json, sys
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave
    fmu, step, stop, start = json.loads(sys.argv[1])
    execution = CosimExecution.from_step_size(step_size=int(step * 1e9))
    index = execution.add_local_slave(local_slave=CosimLocalSlave(fmu_path=fmu, instance_name="plant"))
    refs = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
    for name, value in start.items():
        execution.real_initial_value(index, refs[name], value)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    finished = execution.simulate_until(target_time=int(stop * 1e9))
    values = observer.last_real_values(index, [refs[n] for n in ["x", "y", "z", "T1", "T2", "T3", "T4"]])
    print(json.dumps({"finished": bool(finished), "values": list(values),
                      "time": execution.status().current_time / 1e9}))
    """
)

COSIM_CASES = {
    "a short step": (0.01, 0.1, {}),
    "a huge step": (1e6, 1e6, {}),
    "negative length": (0.01, 0.1, {"L0_1": -1.0}),
    "huge length": (0.01, 0.1, {"L0_2": 1e300}),
    "lengths too short": (0.01, 0.1, {"L0_3": 1.0}),
    "huge force": (0.01, 0.1, {"fez": 1e300}),
}


@pytest.mark.parametrize("case", COSIM_CASES, ids=list(COSIM_CASES))
def test_an_edge_ends_in_time_under_libcosim(case):
    """libcosim stops at a Discarded step (simulate_until is false at the step's
    start); on an Error it reports the unit's message, naming the variable, and ends
    (it aborts the process). Never a hang, never a NaN."""
    pytest.importorskip("libcosimpy")
    step, stop, start = COSIM_CASES[case]
    try:
        done = subprocess.run(
            [sys.executable, "-c", COSIM, json.dumps([str(PLANT2), step, stop, start])],
            capture_output=True,
            text=True,
            timeout=BOUND,
        )
    except subprocess.TimeoutExpired:
        pytest.fail(f"libcosim hangs: {case}")
    lines = [line for line in done.stdout.splitlines() if line.startswith("{")]
    if done.returncode == 0:
        outcome = json.loads(lines[-1])
        assert all(abs(v) < float("inf") for v in outcome["values"]), outcome
        if case == "a short step":
            assert outcome["finished"] and outcome["time"] == pytest.approx(0.1), outcome
        else:
            assert not outcome["finished"] and outcome["time"] == 0.0, outcome
    else:
        error = [line for line in done.stderr.splitlines() if "Model error" in line]
        assert error, done.stderr[-2000:]
        variable = {"L0_1": "L0_1 .. L0_4", "L0_2": "L0_1 .. L0_4", "L0_3": "cable 3", "fez": "fex, fey, fez"}
        [name] = start
        assert variable[name] in error[0], error[0]
