//! The bridge against ROSCO's `libdiscon.so` from the project venv (`./scripts/venv.sh`
//! installs the `rosco` wheel). Without the venv the tests that need the library say so and
//! return; the error-path tests without it always run.

use std::path::{Path, PathBuf};

use controller::bridge::{Controller, ControllerConfig};
use controller::fmu::ControllerFmu;
use controller::swap::Measurements;
use fmi_layer::Model;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// ROSCO's library: `ROSCO_LIBDISCON`, else the project venv's `rosco/lib/libdiscon.so`.
fn rosco() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("ROSCO_LIBDISCON") {
        return Some(PathBuf::from(p));
    }
    let lib = root().join(".venv/lib");
    std::fs::read_dir(lib).ok()?.flatten().find_map(|e| {
        let p = e.path().join("site-packages/rosco/lib/libdiscon.so");
        p.is_file().then_some(p)
    })
}

fn discon_in() -> PathBuf {
    root().join("controller/DISCON.IN")
}

/// The rated operating point of the turbine (1.5 MW at 188.5 rad/s, 12 m/s).
fn rated() -> Measurements {
    Measurements {
        gen_speed: 188.5,
        rotor_speed: 188.5 / 96.5948,
        gen_torque: 7957.7,
        power: 1.5e6,
        pitch: 0.02,
        wind_speed: 12.0,
    }
}

macro_rules! need_rosco {
    () => {
        match rosco() {
            Some(p) => p,
            None => {
                eprintln!(
                    "skipped: no libdiscon.so (run ./scripts/venv.sh or set ROSCO_LIBDISCON)"
                );
                return;
            }
        }
    };
}

#[test]
fn a_missing_library_is_an_error_naming_it() {
    let cfg = ControllerConfig {
        library: "/nonexistent/libdiscon.so".into(),
        infile: discon_in(),
        dt: 0.01,
    };
    let e = Controller::start(&cfg, 0.0, &rated()).unwrap_err();
    assert!(
        e.contains("/nonexistent/libdiscon.so") && e.contains("does not exist"),
        "{e}"
    );
}

#[test]
fn a_file_that_is_no_library_is_an_error() {
    let cfg = ControllerConfig {
        library: discon_in(), // a text file
        infile: discon_in(),
        dt: 0.01,
    };
    let e = Controller::start(&cfg, 0.0, &rated()).unwrap_err();
    assert!(e.contains("cannot load"), "{e}");
}

#[test]
fn the_fmu_model_outside_an_fmu_names_what_is_missing() {
    if std::env::var_os(controller::fmu::ENV_LIBRARY).is_some() {
        return;
    }
    let mut m = ControllerFmu::new();
    let e = m.initialize(0.0).unwrap_err();
    assert!(
        e.message.contains(controller::fmu::ENV_LIBRARY),
        "{}",
        e.message
    );
    assert!(
        e.message.contains("resources/rosco/lib/libdiscon.so"),
        "{}",
        e.message
    );
}

#[test]
fn rosco_holds_rated_torque_at_rated_speed_and_reports_a_bad_parameter_file() {
    let lib = need_rosco!();
    let cfg = ControllerConfig {
        library: lib.clone(),
        infile: discon_in(),
        dt: 0.01,
    };
    // Just above the pitch loop's reference speed (PC_RefSpd 188.505 rad/s): at 188.5 rad/s,
    // just below it, the pitch loop walks the pitch down to fine pitch and hands the speed to
    // the torque loop (region 2.5), which then demands a little less than rated torque.
    let m = Measurements {
        gen_speed: 188.6,
        rotor_speed: 188.6 / 96.5948,
        ..rated()
    };
    let mut c = Controller::start(&cfg, 0.0, &m).unwrap();
    for k in 1..200 {
        c.call(k as f64 * 0.01, &m).unwrap();
    }
    // At rated speed and power, above rated wind, ROSCO's constant-torque region 3 demands the
    // rated torque P/omega (VS_ConstPower 0: VS_RtTq = 1.5 MW / 188.505 rad/s).
    let d = c.demands();
    assert!((d.gen_torque - 1.5e6 / 188.50482).abs() < 1.0, "{d:?}");
    assert!(d.pitch.is_finite());

    // A parameter file ROSCO cannot read: its own message, as an error.
    let dir = std::env::temp_dir().join(format!("bad-discon-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("DISCON.IN");
    std::fs::write(&bad, "! not a ROSCO parameter file\n").unwrap();
    let e = Controller::start(
        &ControllerConfig {
            library: lib,
            infile: bad,
            dt: 0.01,
        },
        0.0,
        &rated(),
    )
    .unwrap_err();
    let _ = std::fs::remove_dir_all(&dir);
    assert!(e.contains("aviFAIL = -1"), "{e}");
    assert!(
        e.len() > "aviFAIL = -1: ".len() + 40,
        "no message from ROSCO: {e}"
    );
}

#[test]
fn two_controllers_are_independent_and_run_in_parallel_threads() {
    let lib = need_rosco!();
    let cfg = ControllerConfig {
        library: lib,
        infile: discon_in(),
        dt: 0.01,
    };
    // A reference run alone, then the same run in two threads at once beside a different
    // run: with shared static memory the runs would mix.
    let seq = |gain: f64| -> Vec<(f64, f64)> {
        (0..300)
            .map(|k| {
                let mut m = rated();
                m.gen_speed *= 1.0 + gain * (k as f64 * 0.05).sin();
                m.rotor_speed = m.gen_speed / 96.5948;
                m
            })
            .enumerate()
            .map(|(k, m)| (k as f64 * 0.01, m.gen_speed))
            .collect()
    };
    let run = |cfg: ControllerConfig, gain: f64| -> (usize, Vec<(f64, f64)>) {
        let mut first = rated();
        first.gen_speed *= 1.0;
        let mut c = Controller::start(&cfg, 0.0, &first).unwrap();
        let mut out = Vec::new();
        for (t, w) in seq(gain).into_iter().skip(1) {
            let mut m = rated();
            m.gen_speed = w;
            m.rotor_speed = w / 96.5948;
            let d = c.call(t, &m).unwrap();
            out.push((d.gen_torque, d.pitch));
        }
        (c.image_id(), out)
    };
    let (_, alone) = run(cfg.clone(), 0.05);
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(|| run(cfg.clone(), 0.05));
        let b = s.spawn(|| run(cfg.clone(), 0.10));
        (a.join().unwrap(), b.join().unwrap())
    });
    assert_ne!(a.0, b.0, "two instances share one image");
    assert_eq!(
        a.1, alone,
        "a run beside another differs from the same run alone"
    );
    assert_ne!(a.1, b.1, "different inputs gave the same demands");
    // the pitch moves with the speed excursions above rated
    let pitch: Vec<f64> = alone.iter().map(|x| x.1).collect();
    let span = pitch.iter().cloned().fold(f64::MIN, f64::max)
        - pitch.iter().cloned().fold(f64::MAX, f64::min);
    assert!(span > 1e-3, "pitch did not respond: span {span} rad");
}

#[test]
fn fmu_states_that_would_need_the_library_memory_are_refused() {
    let lib = need_rosco!();
    let mut m = ControllerFmu::new();
    m.set_files(&lib, discon_in());
    // before initialization a state is plain data and round-trips
    let before = ControllerFmu::deserialize(&m.serialize()).unwrap();
    assert_eq!(before.serialize(), m.serialize());
    m.initialize(0.0).unwrap();
    m.do_step(0.0, 0.01).unwrap();
    m.do_step(0.01, 0.01).unwrap();
    // a serialized state after initialization cannot carry ROSCO's static memory
    let e = ControllerFmu::deserialize(&m.serialize()).unwrap_err();
    assert!(e.message.contains("cannot be restored"), "{}", e.message);
    // an in-memory copy may be set back only while the library has not moved on
    let snapshot = m.clone();
    m.do_step(0.02, 0.01).unwrap();
    let mut restored = snapshot.clone();
    let e = restored.do_step(0.02, 0.01).unwrap_err();
    assert!(e.message.contains("set back"), "{}", e.message);
    // the instance itself goes on
    m.do_step(0.03, 0.01).unwrap();
    assert_eq!(
        m.get_integer(controller::fmu::table::Var::Calls as u32)
            .unwrap(),
        4
    );
}

#[test]
fn several_calls_per_step_when_dt_is_below_the_step() {
    let lib = need_rosco!();
    let mut m = ControllerFmu::new();
    m.set_files(&lib, discon_in());
    m.set_real(controller::fmu::table::Var::Dt as u32, 0.005)
        .unwrap();
    m.initialize(0.0).unwrap(); // call 0 at t = 0
    m.do_step(0.0, 0.02).unwrap(); // samples 0.005, 0.010, 0.015 in [0, 0.02)
    assert_eq!(
        m.get_integer(controller::fmu::table::Var::Calls as u32)
            .unwrap(),
        4
    );
    m.do_step(0.02, 0.02).unwrap(); // 0.020 .. 0.035
    assert_eq!(
        m.get_integer(controller::fmu::table::Var::Calls as u32)
            .unwrap(),
        8
    );
}

#[test]
fn the_final_call_is_made_once_keeps_the_demands_and_ends_the_run() {
    let lib = need_rosco!();
    let cfg = ControllerConfig {
        library: lib,
        infile: discon_in(),
        dt: 0.01,
    };
    let mut c = Controller::start(&cfg, 0.0, &rated()).unwrap();
    let mut fast = rated();
    fast.gen_speed *= 1.05; // 5 % overspeed: ROSCO pitches, the demands move every call
    fast.rotor_speed *= 1.05;
    for k in 1..100 {
        c.call(k as f64 * 0.01, &fast).unwrap();
    }
    let before = c.demands();
    assert!(!c.finished());
    assert_eq!(c.finish(1.0, &fast), Ok(true));
    assert!(c.finished());
    assert_eq!(c.calls(), 101, "one more call, the final one");
    assert_eq!(c.swap().get(controller::swap::STATUS), -1.0);
    // ROSCO computes no demand at its final call (DISCON.F90 skips the control calculations
    // for status -1): the array's demand records are those of the last regular call.
    assert_eq!(c.demands(), before);
    assert_eq!(c.swap().demands(), before);
    // once only, and no call after it
    assert_eq!(c.finish(1.01, &fast), Ok(false));
    assert_eq!(c.calls(), 101);
    let e = c.call(1.01, &fast).unwrap_err();
    assert!(e.contains("final call at t = 1 s"), "{e}");
    assert_eq!(c.calls(), 101);
}

#[test]
fn the_fmu_model_makes_the_final_call_once_and_refuses_to_step_after_it() {
    let lib = need_rosco!();
    let mut fmu = ControllerFmu::new();
    fmu.finish().unwrap(); // before initialization: nothing to end
    fmu.set_files(lib, discon_in());
    fmu.initialize(0.0).unwrap();
    for k in 0..10 {
        fmu.do_step(k as f64 * 0.01, 0.01).unwrap();
    }
    let calls = fmu
        .get_integer(controller::fmu::table::Var::Calls as u32)
        .unwrap();
    assert!(!fmu.finished());
    fmu.finish().unwrap();
    assert!(fmu.finished());
    let after = fmu
        .get_integer(controller::fmu::table::Var::Calls as u32)
        .unwrap();
    assert_eq!(after, calls + 1);
    fmu.finish().unwrap();
    assert_eq!(
        fmu.get_integer(controller::fmu::table::Var::Calls as u32)
            .unwrap(),
        after
    );
    let e = fmu.do_step(0.1, 0.01).unwrap_err();
    assert!(e.message.contains("final call"), "{}", e.message);
}

// ---- The String parameters discon_library and discon_infile ----------------------------

use controller::fmu::table::Var;

#[test]
fn the_file_parameters_start_empty_and_round_trip_through_the_model_and_its_state() {
    let mut m = ControllerFmu::new();
    assert_eq!(m.get_string(Var::DisconLibrary as u32).unwrap(), "");
    assert_eq!(m.get_string(Var::DisconInfile as u32).unwrap(), "");
    m.set_string(Var::DisconLibrary as u32, "/opt/ctrl/libdiscon.so")
        .unwrap();
    m.set_string(Var::DisconInfile as u32, "tuning/DISCON.IN")
        .unwrap();
    let back = ControllerFmu::deserialize(&m.serialize()).unwrap();
    assert_eq!(
        back.get_string(Var::DisconLibrary as u32).unwrap(),
        "/opt/ctrl/libdiscon.so"
    );
    assert_eq!(
        back.get_string(Var::DisconInfile as u32).unwrap(),
        "tuning/DISCON.IN"
    );
    // not a String variable
    assert!(m.set_string(Var::Dt as u32, "0.01").is_err());
    assert!(m.get_string(Var::Dt as u32).is_err());
}

#[test]
fn a_parameter_path_that_does_not_exist_is_an_error_naming_it_and_its_source() {
    let mut m = ControllerFmu::new();
    m.set_string(Var::DisconLibrary as u32, "/nonexistent/libdiscon.so")
        .unwrap();
    m.set_string(Var::DisconInfile as u32, discon_in().to_str().unwrap())
        .unwrap();
    let e = m.initialize(0.0).unwrap_err();
    assert!(
        e.message
            .contains("controller library /nonexistent/libdiscon.so does not exist")
            && e.message
                .contains("parameter discon_library = \"/nonexistent/libdiscon.so\""),
        "{}",
        e.message
    );
}

#[test]
fn a_relative_parameter_path_is_taken_from_the_current_directory() {
    let mut m = ControllerFmu::new();
    m.set_string(Var::DisconLibrary as u32, "/nonexistent/libdiscon.so")
        .unwrap();
    m.set_string(Var::DisconInfile as u32, "no/such/DISCON.IN")
        .unwrap();
    let cwd = std::env::current_dir().unwrap();
    let (lib, infile) = m.files().unwrap();
    assert_eq!(lib, PathBuf::from("/nonexistent/libdiscon.so"));
    assert_eq!(infile, cwd.join("no/such/DISCON.IN"));
}

#[test]
fn rosco_runs_from_the_file_parameters() {
    let lib = need_rosco!();
    let mut m = ControllerFmu::new();
    m.set_string(Var::DisconLibrary as u32, lib.to_str().unwrap())
        .unwrap();
    m.set_string(Var::DisconInfile as u32, discon_in().to_str().unwrap())
        .unwrap();
    m.initialize(0.0).unwrap();
    m.do_step(0.0, 0.02).unwrap();
    assert_eq!(m.get_integer(Var::Calls as u32).unwrap(), 2);
    m.finish().unwrap();
}
