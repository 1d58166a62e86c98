"""Helpers of the plant FMU tests (`CableRobotPlant`): the FMUs, their start values,
a Co-Simulation instance stepped from Python, and a PD controller on the pose."""

import functools
import os
import pathlib
import subprocess

import numpy as np
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

# The workspace root (as in conftest.py, without pytest: closed_loop.py runs alone).
ROOT = pathlib.Path(os.environ.get("CABLESTAB_ROOT", pathlib.Path(__file__).resolve().parents[2]))

PLANT2 = ROOT / "target/fmu/CableRobotPlant.fmu"
PLANT3 = ROOT / "target/fmu/CableRobotPlant-fmi3.fmu"
PLANTS = [PLANT2, PLANT3]
# The plant's spiral feed-forward table (cargo xtask test passes the example's path).
SPIRAL_LENGTHS = pathlib.Path(os.environ.get("CABLESTAB_SPIRAL_LENGTHS", ROOT / "target/debug/examples/spiral_lengths"))
LENGTHS = ["L0_1", "L0_2", "L0_3", "L0_4"]
POSITION = ["x", "y", "z"]
VELOCITY = ["vx", "vy", "vz"]
TENSIONS = ["T1", "T2", "T3", "T4"]
# The paper's start pose, where the default lengths hold the robot at rest.
START = np.array([28.5, 20.0, 10.0])
PULLEYS = np.array([[0.0, 0.0, 23.0], [100.0, 0.0, 23.0], [100.0, 90.0, 23.0], [0.0, 90.0, 23.0]])


def start_values(fmu, names):
    """The start values of `names` in the model description of `fmu`."""
    by_name = {v.name: v for v in read_model_description(str(fmu)).modelVariables}
    return np.array([float(by_name[n].start) for n in names])


class Plant:
    """A Co-Simulation instance of the plant stepped by a Python master."""

    def __init__(self, unzipped, version, start=None, name="plant"):
        directory, md = unzipped
        self.version = version
        self.refs = {v.name: v.valueReference for v in md.modelVariables}
        cls = FMU2Slave if version == 2 else FMU3Slave
        self.fmu = cls(
            guid=md.guid,
            unzipDirectory=directory,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate()
        if version == 2:
            self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        for key, value in (start or {}).items():
            self.set([key], [value])
        self.fmu.exitInitializationMode()
        self.time = 0.0

    def set(self, names, values):
        refs = [self.refs[n] for n in names]
        values = [float(v) for v in values]
        if self.version == 2:
            self.fmu.setReal(refs, values)
        else:
            self.fmu.setFloat64(refs, values)

    def get(self, names):
        refs = [self.refs[n] for n in names]
        return np.array(self.fmu.getReal(refs) if self.version == 2 else self.fmu.getFloat64(refs))

    def step(self, h):
        self.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def structure_matrix(position):
    """Unit vectors from P towards each pulley (columns)."""
    chords = PULLEYS - position
    return (chords / np.linalg.norm(chords, axis=1)[:, None]).T


class PoseController:
    """A PD controller on the pose error that commands winch lengths.

    The Cartesian force `F = kp (P_ref - P) - kd v` is distributed on the cables by the
    pseudo-inverse of the structure matrix at the reference pose (tension changes
    dT = A^+ F), and each change of tension becomes a change of unstrained length
    through the cable's axial stiffness: dL0_i = -dT_i L0_i / EA. The feed-forward
    lengths hold the reference pose at rest."""

    def __init__(self, reference, lengths, stiffness, kp, kd):
        self.reference = np.asarray(reference, dtype=float)
        self.lengths = np.asarray(lengths, dtype=float)
        self.stiffness = stiffness
        self.kp, self.kd = kp, kd
        self.distribution = np.linalg.pinv(structure_matrix(self.reference))

    def lengths_for(self, position, velocity):
        force = self.kp * (self.reference - position) - self.kd * velocity
        tensions = self.distribution @ force
        return self.lengths - tensions * self.lengths / self.stiffness


def step_response(times, values, final, start):
    """Settling time (last exit from the 2 % band around `final`, relative to the
    step size |final - start|) and overshoot (largest excursion beyond `final`, as a
    fraction of the step size)."""
    size = abs(final - start)
    outside = np.nonzero(np.abs(values - final) > 0.02 * size)[0]
    if len(outside) == 0:
        settling = 0.0
    elif outside[-1] + 1 < len(times):
        settling = times[outside[-1] + 1] - times[0]
    else:
        settling = np.inf  # still outside the band at the end
    beyond = (values - final) * np.sign(final - start)
    return settling, max(0.0, beyond.max()) / size


@functools.cache
def spiral_feed_forward(step):
    """The spiral's feed-forward lengths every `step` s (the `spiral_lengths` example,
    built by `cargo xtask test`), as an fmpy signal table with the reference pose;
    computed once for both FMI versions (the dev build takes seconds)."""
    out = subprocess.run([str(SPIRAL_LENGTHS), repr(step), "10"], check=True, capture_output=True, text=True).stdout
    rows = np.array([[float(v) for v in line.split(",")] for line in out.splitlines()[1:]])
    names = ["time"] + LENGTHS + ["x_ref", "y_ref", "z_ref", "vx_ref", "vy_ref", "vz_ref"]
    table = np.zeros(len(rows), dtype=[(n, float) for n in names])
    for k, name in enumerate(names):
        table[name] = rows[:, k]
    return table
