"""A small, version-neutral driver over fmpy's low-level FMU2Slave / FMU3Slave classes, for
tests that need more control than simulate_fmu (FMU state, resets)."""
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave


class Driver:
    def __init__(self, path, name="instance"):
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.v3 = self.md.fmiVersion.startswith("3")
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        cls = FMU3Slave if self.v3 else FMU2Slave
        self.fmu = cls(guid=self.md.guid, unzipDirectory=self.dir,
                       modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate()

    def initialize(self, start_values=None, start_time=0.0):
        if not self.v3:
            self.fmu.setupExperiment(startTime=start_time)
        for name, value in (start_values or {}).items():
            self.set(name, value)
        self.fmu.enterInitializationMode(**({"startTime": start_time} if self.v3 else {}))
        self.fmu.exitInitializationMode()

    def get(self, *names):
        vrs = [self.vr[n] for n in names]
        return self.fmu.getFloat64(vrs) if self.v3 else self.fmu.getReal(vrs)

    def set(self, name, value):
        if self.v3:
            self.fmu.setFloat64([self.vr[name]], [value])
        else:
            self.fmu.setReal([self.vr[name]], [value])

    def step(self, t, h):
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def get_state(self):
        return self.fmu.getFMUState() if self.v3 else self.fmu.getFMUstate()

    def set_state(self, state):
        return self.fmu.setFMUState(state) if self.v3 else self.fmu.setFMUstate(state)

    def free_state(self, state):
        return self.fmu.freeFMUState(state) if self.v3 else self.fmu.freeFMUstate(state)

    def serialize(self, state):
        return self.fmu.serializeFMUState(state) if self.v3 else self.fmu.serializeFMUstate(state)

    def deserialize(self, data):
        return self.fmu.deserializeFMUState(data) if self.v3 else self.fmu.deSerializeFMUstate(data)

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
