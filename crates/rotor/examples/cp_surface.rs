//! The rotor's power, thrust and torque coefficients on a uniform tip-speed-ratio × pitch grid,
//! written in the ROSCO toolbox's `Cp_Ct_Cq.txt` format (`rosco.toolbox.utilities.load_from_txt`
//! reads it; `controller/tune.py` tunes ROSCO from it).
//!
//! ```sh
//! cargo run --release -p rotor --example cp_surface -- controller/Cp_Ct_Cq.txt
//! ```
//!
//! With the default [`RotorParameters`] (and any parameter set the public API accepts), at wind
//! speed `v` and rotor speed `ω = λ v / R`:
//!
//! - `Cp = P / (½ ρ π R² v³)`, `Ct = T / (½ ρ π R² v²)`, `Cq = Q / (½ ρ π R³ v²)`,
//!
//! so that `Cp = λ Cq`. The blade-element model has no Reynolds-number or compressibility
//! effect, so the coefficients depend on `λ` and pitch only; `v` is the rated wind speed.
//!
//! The grid is uniform in both axes because the toolbox's tuning differentiates the surface
//! with the first grid step: λ from 2 to 14 in steps of 0.25, pitch from −10° to 30° in steps of
//! 1°. Optional arguments after the path: `tsr_min tsr_max tsr_step pitch_min_deg pitch_max_deg
//! pitch_step_deg`.

use std::f64::consts::PI;
use std::fmt::Write as _;

use rotor::aero::{Inflow, RotorParameters, RATED_WIND_SPEED};

/// A uniform axis `start, start + step, …` up to `end` (inclusive within a millionth of a step).
fn uniform_axis(start: f64, end: f64, step: f64) -> Result<Vec<f64>, String> {
    if !(step > 0.0 && end >= start && start.is_finite() && end.is_finite()) {
        return Err(format!(
            "axis {start}..{end} step {step}: need a finite start <= end and a step > 0"
        ));
    }
    let n = ((end - start) / step + 1e-6).floor() as usize + 1;
    Ok((0..n).map(|i| start + i as f64 * step).collect())
}

/// `(Cp, Ct, Cq)` at tip-speed ratio `tsr` and pitch `pitch` (rad), wind speed `v` (m/s).
fn coefficients(
    rotor: &RotorParameters,
    tsr: f64,
    pitch: f64,
    v: f64,
) -> Result<(f64, f64, f64), String> {
    let omega = tsr * v / rotor.radius;
    let loads = rotor
        .loads(&Inflow { v, omega, pitch })
        .map_err(|e| format!("rotor at tsr {tsr}, pitch {pitch} rad: {e}"))?;
    let area = PI * rotor.radius * rotor.radius;
    let q_dyn = 0.5 * rotor.rho * v * v;
    let cp = loads.torque * omega / (q_dyn * area * v);
    let ct = loads.thrust / (q_dyn * area);
    let cq = loads.torque / (q_dyn * area * rotor.radius);
    Ok((cp, ct, cq))
}

/// The file in the layout of `rosco.toolbox.utilities.write_rotor_performance`: pitch axis in
/// degrees (matrix columns), λ axis (matrix rows), the wind speed, then the Cp, Ct and Cq
/// matrices. The header avoids the words the toolbox's reader keys on.
fn write_table(
    rotor: &RotorParameters,
    tsr: &[f64],
    pitch_deg: &[f64],
    v: f64,
) -> Result<String, String> {
    let mut tables = [String::new(), String::new(), String::new()];
    for &l in tsr {
        for &p in pitch_deg {
            let c = coefficients(rotor, l, p * PI / 180.0, v)?;
            for (t, x) in tables.iter_mut().zip([c.0, c.1, c.2]) {
                let _ = write!(t, "{x:.6}   ");
            }
        }
        for t in &mut tables {
            t.push('\n');
        }
    }
    let mut s = String::new();
    s.push_str(
        "# ----- Rotor performance tables of Rotor.fmu (rotor crate, default blade) -----\n",
    );
    s.push_str("# ------------ Written by crates/rotor/examples/cp_surface.rs ------------\n\n");
    let _ = writeln!(
        s,
        "# Pitch angle vector, {} entries - x axis (matrix columns) (deg)",
        pitch_deg.len()
    );
    for p in pitch_deg {
        let _ = write!(s, "{p:.4}   ");
    }
    let _ = writeln!(
        s,
        "\n# TSR vector, {} entries - y axis (matrix rows) (-)",
        tsr.len()
    );
    for l in tsr {
        let _ = write!(s, "{l:.4}    ");
    }
    s.push_str("\n# Wind speed vector - z axis (m/s)\n");
    let _ = writeln!(s, "{v:.4}    ");
    for (title, t) in [
        ("# Power coefficient", &tables[0]),
        ("#  Thrust coefficient", &tables[1]),
        ("# Torque coefficient", &tables[2]),
    ] {
        let _ = write!(s, "\n{title}\n\n{t}\n");
    }
    Ok(s)
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = args.first().ok_or(
        "usage: cp_surface OUT.txt [tsr_min tsr_max tsr_step pitch_min_deg pitch_max_deg pitch_step_deg]",
    )?;
    let mut grid = [2.0, 14.0, 0.25, -10.0, 30.0, 1.0];
    if args.len() > 1 {
        if args.len() != 7 {
            return Err("give all six grid numbers or none".into());
        }
        for (g, a) in grid.iter_mut().zip(&args[1..]) {
            *g = a.parse().map_err(|e| format!("grid number {a:?}: {e}"))?;
        }
    }
    let tsr = uniform_axis(grid[0], grid[1], grid[2])?;
    if tsr[0] <= 0.0 {
        return Err(format!("tsr_min = {} must be > 0", tsr[0]));
    }
    let pitch = uniform_axis(grid[3], grid[4], grid[5])?;
    let rotor = RotorParameters::default();
    let text = write_table(&rotor, &tsr, &pitch, RATED_WIND_SPEED)?;
    std::fs::write(path, text).map_err(|e| format!("{path}: {e}"))?;
    println!(
        "{path}: Cp, Ct, Cq on {} tip-speed ratios x {} pitch angles",
        tsr.len(),
        pitch.len()
    );
    Ok(())
}

fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("cp_surface: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}
