"""An FMU error in the middle of a case ends that case, as FMI 2.0 says (section 2.1.3: after
fmi2Error "the simulation cannot be continued with this FMU instance"): the study runner stops
at the step that failed and names it, and the case becomes a failed row."""

import numpy as np
import pytest

from drivetrain.simulate import CaseError, _step_size, simulate_libcosim


def test_an_fmu_error_mid_run_ends_the_case_at_that_step(fmu_dir):
    osp = fmu_dir / "OspSystemStructure_OpenLoop.xml"
    h = _step_size(osp)
    v = np.full(100, 11.0)
    v[40] = -1.0  # Rotor.fmu's input v has the minimum 0: fmi2SetReal refuses it (fmi2Error)
    extra = {"wind_input": "rotor.v", "scalars": []}
    with pytest.raises(CaseError, match=rf"libcosim step 40 \(t = {40 * h:.2f} s\) failed") as e:
        simulate_libcosim(fmu_dir, osp, {}, v, h, ["gearbox.M"], extra)
    assert "rotor" in str(e.value) and "v = -1 m/s is below its minimum" in str(e.value)
    # the same wind without the bad sample runs to the end
    v[40] = 11.0
    record, _ = simulate_libcosim(fmu_dir, osp, {}, v, h, ["gearbox.M"], extra)
    assert np.isfinite(record["gearbox.M"]).all()
