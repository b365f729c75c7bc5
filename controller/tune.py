"""Tune NREL's ROSCO for the Rotor ↔ Gearbox ↔ Generator turbine with ROSCO's own toolbox.

    .venv/bin/python controller/tune.py            # writes controller/DISCON.IN
    .venv/bin/python controller/tune.py --check    # fails when the committed files are stale

Inputs, all from this repository:

- ``controller/Cp_Ct_Cq.txt``: the Rotor's power, thrust and torque coefficients on a uniform
  tip-speed-ratio × pitch grid, written by ``cargo run --release -p rotor --example cp_surface
  -- controller/Cp_Ct_Cq.txt`` (the toolbox differentiates the surface with the first grid step,
  so the grid must be uniform);
- ``controller/tune.yaml``: the toolbox's own input format (turbine and controller parameters),
  validated and completed with defaults by ``rosco.toolbox.inputs.validation.load_rosco_yaml``;
- the drive train's rigid-body inertia referred to the rotor shaft, computed here from the
  Gearbox's default parameters (the start values in the committed
  ``modelDescription/modelDescription.xml``) as
  ``J = J_A + J_B i_p²`` (docs/model.md, two-mass model).

The toolbox's ``Turbine`` is filled by hand (no OpenFAST files): rotor radius, air density and
the gear ratio from the Rotor's and Gearbox's defaults, the Cp/Ct/Cq surfaces from the file.
Efficiencies are 100 % (the toolbox wants percent): the Gearbox is lossless and the Generator's
default efficiency is 1. ``Controller.tune_controller`` then computes the gains, and
``write_DISCON`` writes ``controller/DISCON.IN`` (with ``PerfFileName`` pointing at the Cp file
beside it); the toolbox's steady operating schedule goes to
``controller/rosco_operating_points.csv``.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import math
import pathlib
import sys
import tempfile
import xml.etree.ElementTree as ET

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent
CP_FILE = HERE / "Cp_Ct_Cq.txt"
YAML_FILE = HERE / "tune.yaml"
DISCON_FILE = HERE / "DISCON.IN"
OP_FILE = HERE / "rosco_operating_points.csv"

# Rotor.fmu defaults (crates/rotor/src/fmu/table.rs): tip radius, hub radius, air density.
ROTOR_RADIUS = 38.5  # m
HUB_RADIUS = 1.5  # m
RHO = 1.225  # kg/m3


def gearbox_defaults(xml: pathlib.Path) -> dict[str, float]:
    """Start values of the Gearbox's Real and Integer parameters, from its modelDescription.xml."""
    root = ET.parse(xml).getroot()
    out = {}
    for sv in root.iter("ScalarVariable"):
        for child in sv:
            if child.tag in ("Real", "Integer") and child.get("start") is not None:
                out[sv.get("name")] = float(child.get("start"))
    return out


def drivetrain_inertia(g: dict[str, float]) -> tuple[float, float]:
    """(total rigid-body inertia referred to the rotor shaft in kg.m2, total ratio N).

    J = J_A + J_B i_p², with J_A the rotor-side inertia (rotor, carrier, orbiting and spinning
    planets, the sun referred through i_p) and J_B the inertia downstream of the sun shaft
    referred to wheel 4 (docs/model.md, two-mass model)."""
    i_p = 1 + g["z_ring"] / g["z_sun"]
    i_2 = g["z_4"] / g["z_4p"]
    i_3 = g["z_5"] / g["z_5p"]
    r_sun = g["m_planetary"] * g["z_sun"] / 2
    r_planet = g["m_planetary"] * g["z_planet"] / 2
    a = r_sun + r_planet
    n = g["n_planets"]
    j_a = (g["J_rotor"] + g["J_carrier"] + n * g["m_planet"] * a**2
           + n * g["J_planet"] * (1 - g["z_ring"] / g["z_planet"]) ** 2 + g["J_sun"] * i_p**2)
    j_b = g["J_4"] + g["J_int"] * i_2**2 + (g["J_5p"] + g["J_gen"]) * (i_2 * i_3) ** 2
    return j_a + j_b * i_p**2, i_p * i_2 * i_3


# The stall floor of the minimum pitch (``stall_floor``): the Cp-maximising pitch at this
# fraction of rated rotor speed. None (the committed tuning): no floor, the toolbox's PS_Mode of
# tune.yaml as it is; docs/controller.md has the runs with and without it
# (``turbulence_scan.py --set floor_speed=1.0``).
FLOOR_SPEED = None


def stall_floor(turbine, ctrl, speed_fraction: float) -> np.ndarray:
    """Minimum blade pitch in rad at each wind speed of the toolbox's schedule (``ctrl.v``):
    the pitch that maximises Cp at the tip-speed ratio of ``speed_fraction`` × rated rotor
    speed, never below the fine pitch.

    Below that pitch ∂Cp/∂θ > 0: the blade is stalled, and pitching towards feather *raises*
    the aerodynamic torque, so the pitch loop (which pitches up to slow the rotor) would feed an
    overspeed. Above rated wind at fine pitch the rotor is stalled beyond 15.5 m/s even at rated
    speed (tip-speed ratio < 4.75, Cp(0°) falls to 0.067 at 20 m/s), so a lull that brings the
    pitch to fine pitch and a gust after it leave the rotor trapped in stall. ROSCO applies this
    table as its minimum pitch against the filtered wind speed (``PS_Mode 1``). The principle is
    the toolbox's own Cp-maximising minimum pitch (its ``PS_Mode 2``, which it applies below
    rated at the minimum rotor speed), here applied above rated at the lower edge of the speed
    band. The toolbox's ``PS_Mode 1`` table (thrust peak shaving) would be the other choice; it
    cost 8-10 % of the mean power at 16 and 20 m/s (docs/controller.md)."""
    from scipy.interpolate import RegularGridInterpolator

    pitch = np.asarray(turbine.pitch_initial_rad)
    tsr = np.asarray(turbine.TSR_initial)
    cp = RegularGridInterpolator((tsr, pitch), np.asarray(turbine.Cp_table))
    grid = np.linspace(pitch[0], pitch[-1], 1 + int(round(np.degrees(pitch[-1] - pitch[0]) * 10)))
    out = np.empty(len(ctrl.v))
    for i, v in enumerate(ctrl.v):
        lam = float(np.clip(speed_fraction * turbine.rated_rotor_speed * turbine.rotor_radius / v,
                            tsr[0], tsr[-1]))
        best = grid[int(np.argmax(cp(np.column_stack([np.full_like(grid, lam), grid]))))]
        out[i] = max(ctrl.min_pitch, best)
    return out


def fine_pitch_optimum(tsr, pitch, cp, fine_pitch: float) -> tuple[float, float]:
    """(TSR, Cp) of the largest Cp at the surface's pitch nearest `fine_pitch` (rad); `cp` is
    indexed [TSR, pitch] as the toolbox's ``load_from_txt`` returns it."""
    j = int(np.argmin(np.abs(np.asarray(pitch) - fine_pitch)))
    i = int(np.argmax(cp[:, j]))
    return float(tsr[i]), float(cp[i, j])


def tune(out: pathlib.Path, gearbox_xml: pathlib.Path, overrides: dict | None = None) -> dict:
    """Tune with the settings of ``controller/tune.yaml``, any ``controller_params`` in
    ``overrides`` replacing the file's (the scan of ``controller/turbulence_scan.py``), and
    write the DISCON file ``out``."""
    from rosco.toolbox import controller as ros_controller
    from rosco.toolbox import turbine as ros_turbine
    from rosco.toolbox import utilities as ros_utilities
    from rosco.toolbox.inputs.validation import load_rosco_yaml

    inputs = load_rosco_yaml(str(YAML_FILE))
    turbine_params = inputs["turbine_params"]
    controller_params = inputs["controller_params"]
    overrides = dict(overrides or {})
    floor_speed = overrides.pop("floor_speed", FLOOR_SPEED)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(controller_params.get(key), dict):
            controller_params[key].update(value)  # e.g. filter_params: {f_we_cornerfreq: 0.6}
        else:
            controller_params[key] = value

    j_total, ratio = drivetrain_inertia(gearbox_defaults(gearbox_xml))
    # The toolbox adds generator_inertia * Ng^2 to rotor_inertia; everything is in J_total.
    turbine_params["rotor_inertia"] = j_total

    turbine = ros_turbine.Turbine(turbine_params)
    turbine.TurbineName = "Gearbox-1.5MW"
    turbine.TipRad = turbine.rotor_radius = ROTOR_RADIUS
    turbine.Rhub = HUB_RADIUS
    turbine.NumBl = 3
    turbine.rho = RHO
    turbine.Ng = ratio
    turbine.GenEff = 100.0  # percent
    turbine.GBoxEff = 100.0  # percent
    turbine.generator_inertia = 0.0
    turbine.J = j_total
    turbine.rated_torque = turbine.rated_power / (
        turbine.GenEff / 100 * turbine.rated_rotor_speed * turbine.Ng)
    pitch, tsr, cp, ct, cq = ros_utilities.load_from_txt(str(CP_FILE))
    turbine.pitch_initial_rad, turbine.TSR_initial = pitch, tsr
    turbine.Cp_table, turbine.Ct_table, turbine.Cq_table = cp, ct, cq
    turbine.Cp = ros_turbine.RotorPerformance(cp, pitch, tsr)
    turbine.Ct = ros_turbine.RotorPerformance(ct, pitch, tsr)
    turbine.Cq = ros_turbine.RotorPerformance(cq, pitch, tsr)
    fine_pitch = float(controller_params.get("min_pitch", turbine.Cp.pitch_opt))
    if not turbine.TSR_operational:
        # Below rated the blades stay on the fine pitch, so the power-maximising tip-speed ratio
        # is the Cp optimum at that pitch. The toolbox's default is the optimum of the whole
        # surface, which for this rotor lies at another pitch (tune.yaml, min_pitch).
        turbine.TSR_operational = fine_pitch_optimum(tsr, pitch, cp, fine_pitch)[0]
    turbine.Cp_operational = turbine.Cp.interp_surface(fine_pitch, turbine.TSR_operational)

    ctrl = ros_controller.Controller(controller_params)
    ctrl.tune_controller(turbine)
    if floor_speed is not None:
        ctrl.ps_min_bld_pitch = stall_floor(turbine, ctrl, floor_speed)
        ctrl.PS_Mode = 1
    ros_utilities.write_DISCON(turbine, ctrl, param_file=str(out), txt_filename=CP_FILE.name)
    return {
        "operating_points": {
            "v": np.asarray(ctrl.v), "omega_rotor": np.asarray(ctrl.omega_op),
            "pitch": np.asarray(ctrl.pitch_op), "tsr": np.asarray(ctrl.TSR_op),
            "power": np.asarray(ctrl.power_op), "cp": np.asarray(ctrl.Cp_op).ravel(),
        },
        "J_total": j_total, "N": ratio, "TSR_opt": turbine.Cp.TSR_opt,
        "TSR_operational": turbine.TSR_operational, "fine_pitch_deg": math.degrees(fine_pitch),
        "Cp_max": turbine.Cp.max, "pitch_opt_deg": math.degrees(turbine.Cp.pitch_opt),
        "rated_torque": turbine.rated_torque, "turbine": turbine, "controller": ctrl,
    }


def write_operating_points(path: pathlib.Path, op: dict) -> None:
    """The toolbox's steady operating schedule (``Controller.v``, ``omega_op``, ``pitch_op``,
    ``TSR_op``, ``power_op``, ``Cp_op`` after ``tune_controller``) as CSV."""
    cols = ["v", "omega_rotor", "pitch", "tsr", "power", "cp"]
    lines = ["# ROSCO toolbox steady operating points of the tuned controller (controller/tune.py)",
             "# v [m/s], omega_rotor [rad/s], pitch [rad], tsr [-], power [W], cp [-]",
             ",".join(cols)]
    for row in zip(*(op[c] for c in cols)):
        lines.append(",".join(f"{float(x):.6g}" for x in row))
    path.write_text("\n".join(lines) + "\n")


def _body(path: pathlib.Path) -> list[str]:
    """The file without its comment lines (write_DISCON stamps the date in one)."""
    return [line for line in path.read_text().splitlines() if not line.startswith("!")]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true",
                    help="tune into a temporary file and compare it with controller/DISCON.IN")
    ap.add_argument("--gearbox-xml", type=pathlib.Path,
                    default=REPO / "modelDescription" / "modelDescription.xml",
                    help="the Gearbox's model description (default: the committed one)")
    args = ap.parse_args(argv)
    target = DISCON_FILE
    tmp = None
    if args.check:
        tmp = tempfile.TemporaryDirectory()
        target = pathlib.Path(tmp.name) / "DISCON.IN"
    log = io.StringIO()
    with contextlib.redirect_stdout(log):
        info = tune(target, args.gearbox_xml)
    print(f"J = {info['J_total']:.6g} kg.m2, N = {info['N']:.6g}, "
          f"TSR {info['TSR_operational']:.4g} (optimum at the fine pitch "
          f"{info['fine_pitch_deg']:.3g} deg), surface optimum Cp_max = {info['Cp_max']:.4g} "
          f"at TSR {info['TSR_opt']:.4g}, pitch {info['pitch_opt_deg']:.3g} deg, "
          f"rated torque {info['rated_torque']:.6g} N.m (generator side)")
    op_target = target.parent / OP_FILE.name
    write_operating_points(op_target, info["operating_points"])
    if args.check:
        same = _body(target) == _body(DISCON_FILE) and op_target.read_text() == OP_FILE.read_text()
        tmp.cleanup()
        if not same:
            print("controller/DISCON.IN is stale: run controller/tune.py", file=sys.stderr)
            return 1
        print("controller/DISCON.IN is current")
        return 0
    print(f"wrote {target} and {op_target}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
