"""A thin importer around fmpy's FMU2Slave: logger capture, access by name, status of failed calls."""

from ctypes import byref

from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    calloc,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    free,
)

FMI2_OK, FMI2_WARNING, FMI2_DISCARD, FMI2_ERROR, FMI2_FATAL = range(5)

OUTPUTS = ["delta", "delta_sync", "delta_vib", "M", "alpha_sun", "omega_rotor", "omega_gen"]


class Slave:
    """One FMU2Slave instance with a logger that records (status, category, message)."""

    def __init__(
        self,
        model_description,
        unzip_directory,
        guid=None,
        instance_name="gearbox",
        memory_callbacks=True,
        logging_on=False,
    ):
        self.md = model_description
        self.vr = {v.name: v.valueReference for v in model_description.modelVariables}
        self.type = {v.name: v.type for v in model_description.modelVariables}
        self.messages = []
        self.fmu = FMU2Slave(
            guid=model_description.guid if guid is None else guid,
            unzipDirectory=unzip_directory,
            modelIdentifier=model_description.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        self._callbacks = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        self._callbacks.logger = self._logger
        if memory_callbacks:
            self._callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
            self._callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        try:
            # fmpy's native proxy formats the variadic message before it reaches Python
            from fmpy.logging import addLoggerProxy

            addLoggerProxy(byref(self._callbacks))
        except Exception:  # pragma: no cover - the proxy is optional
            pass
        self._alive = False
        self.fmu.instantiate(callbacks=self._callbacks, loggingOn=logging_on)
        self._alive = True

    def _log(self, env, instance_name, status, category, message):
        try:
            self.messages.append(
                (
                    int(status),
                    (category or b"").decode("utf-8", "replace"),
                    (message or b"").decode("utf-8", "replace"),
                )
            )
        except Exception:  # never raise into the FMU
            pass

    # --- life cycle -------------------------------------------------------------------------

    def init(self, start_time=0.0, stop_time=None, **values):
        self.fmu.setupExperiment(startTime=start_time, stopTime=stop_time)
        self.set(**values)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.t = start_time

    def free(self):
        if self._alive:
            self._alive = False
            self.fmu.freeInstance()

    # --- values by name ----------------------------------------------------------------------

    def set(self, **values):
        for name, value in values.items():
            self.set_one(name, value)

    def set_one(self, name, value):
        vr = [self.vr[name]]
        t = self.type[name]
        if t == "Real":
            self.fmu.setReal(vr, [float(value)])
        elif t == "Integer":
            self.fmu.setInteger(vr, [int(value)])
        elif t == "Boolean":
            self.fmu.setBoolean(vr, [bool(value)])
        else:
            raise TypeError(name)

    def real(self, *names):
        vals = self.fmu.getReal([self.vr[n] for n in names])
        return vals[0] if len(names) == 1 else vals

    def outputs(self):
        return dict(zip(OUTPUTS, self.fmu.getReal([self.vr[n] for n in OUTPUTS])))

    def step(self, h):
        self.fmu.doStep(self.t, h)
        self.t += h

    def messages_since(self, n):
        return self.messages[n:]

    def resume(self, state):
        """After an fmi2Error the instance is in state Error (FMI 2.0 section 2.1.3): it refuses
        fmi2EnterInitializationMode as an illegal call sequence, and restoring ``state``, an FMU
        state taken before the error, brings the run back."""
        n = len(self.messages)
        assert call_status(self.fmu.enterInitializationMode) == FMI2_ERROR
        assert any("called in state Error" in m for (_, _, m) in self.messages[n:]), self.messages[n:]
        self.fmu.setFMUstate(state)


def call_status(fn, *args, **kwargs):
    """The FMI status of a call: 0 (OK) when fmpy does not raise, else the status it raised with."""
    try:
        fn(*args, **kwargs)
    except FMICallException as e:
        return e.status
    return FMI2_OK
