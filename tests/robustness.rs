//! Robustness of `Gearbox` through its C ABI: fuzz regressions, memory growth, threads, two
//! importers in one process, nothing lost after rejected calls, long runs.
//!
//! Fuzz crash inputs live in `fuzz/regressions/<target>/` and are replayed here through the
//! same decoders the fuzz targets use (`fuzz/common/harness.rs`).

mod common;

#[path = "../fuzz/common/harness.rs"]
mod harness;

use harness::{vr, Api, Fmu, ERROR, OK};
use std::path::{Path, PathBuf};

const RATED_Q2: f64 = 1.5e6 / (1800.0 * 2.0 * std::f64::consts::PI / 60.0);

fn replay(target: &str, run: fn(&[u8])) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/regressions")
        .join(target);
    let mut n = 0;
    // an empty directory is not kept by git: no inputs yet
    let entries = std::fs::read_dir(&dir)
        .map(|d| d.flatten().collect())
        .unwrap_or_else(|_| Vec::new());
    for entry in entries {
        let path = entry.path();
        if path.is_file() && path.extension().is_none_or(|e| e != "md") {
            let data = std::fs::read(&path).unwrap();
            eprintln!("replaying {}", path.display());
            run(&data);
            n += 1;
        }
    }
    eprintln!("{target}: {n} regression inputs replayed");
}

#[test]
fn fuzz_regressions_calls() {
    replay("calls", harness::run_calls);
}

#[test]
fn fuzz_regressions_deserialize() {
    replay("deserialize", harness::run_deserialize);
}

#[test]
fn fuzz_regressions_params() {
    replay("params", harness::run_params);
}

/// Findings not fixed yet, kept in `fuzz/regressions/open/<target>/` (see
/// `fuzz/regressions/README.md`; outside the directories the fuzz targets read as corpora,
/// which would stop at them): each must still fail its target's checks. Once one passes, its
/// fix has landed: move the input to `fuzz/regressions/<target>/`, where it is replayed with
/// the fixed ones.
#[test]
fn open_fuzz_findings_still_fail() {
    type Run = fn(&[u8]);
    let targets: [(&str, Run); 3] = [
        ("calls", harness::run_calls),
        ("deserialize", harness::run_deserialize),
        ("params", harness::run_params),
    ];
    for (target, run) in targets {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("fuzz/regressions/open")
            .join(target);
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            let data = std::fs::read(&path).unwrap();
            eprintln!(
                "open finding {} (its check is expected to fail):",
                path.display()
            );
            let failed = std::panic::catch_unwind(|| run(&data)).is_err();
            assert!(
                failed,
                "{} passes every check now: move it to fuzz/regressions/{target}/ and its \
                 README line to the fixed findings",
                path.display()
            );
        }
    }
}

/// Rated load, balanced: Q1 = N·Q2, rotor at rated speed, preloaded.
fn rated(f: &Fmu) -> (f64, f64) {
    let fresh = f.get_state().unwrap();
    let n = f.get_reals(&[vr::N]);
    // N is calculated: readable from initialization mode on; the refusal is an fmi2Error,
    // after which a restore brings the instance back (FMI 2.0 section 2.1.3)
    assert!(n.is_err(), "N before initialization");
    f.resume(fresh);
    assert_eq!(f.free_state(fresh), OK);
    assert_eq!(f.setup(0.0), OK);
    assert_eq!(f.enter(), OK);
    let n = f.get_reals(&[vr::N]).unwrap()[0];
    let q1 = n * RATED_Q2;
    assert_eq!(
        f.set_reals(
            &[vr::OMEGA_ROTOR_START],
            &[1800.0 * std::f64::consts::PI / 30.0 / n]
        ),
        OK
    );
    assert_eq!(f.set_bools(&[vr::PRELOAD], &[1]), OK);
    assert_eq!(f.set_reals(&[vr::Q1, vr::Q2], &[q1, RATED_Q2]), OK);
    assert_eq!(f.exit(), OK);
    (n, q1)
}

/// A deterministic load history for instance `k`: steps of `h`, inputs changing now and then.
fn run_profile(f: &Fmu, k: usize, steps: usize) -> Vec<u64> {
    f.init();
    let mut out = Vec::with_capacity(steps * 7);
    let mut t = 0.0;
    for i in 0..steps {
        if i % 50 == 0 {
            let q2 = RATED_Q2 * (0.5 + 0.1 * ((k + i / 50) % 7) as f64);
            assert_eq!(f.set_reals(&[vr::Q1, vr::Q2], &[96.0 * q2 * 1.01, q2]), OK);
        }
        let h = [1e-3, 5e-4, 2e-3][(i + k) % 3];
        assert_eq!(f.step(t, h), OK);
        t += h;
        out.extend(f.outputs().iter().map(|y| y.to_bits()));
    }
    out
}

#[test]
fn eight_threads_give_bit_identical_results() {
    const STEPS: usize = 2000;
    let sequential: Vec<Vec<u64>> = (0..8)
        .map(|k| run_profile(&Fmu::new("seq"), k, STEPS))
        .collect();
    let parallel: Vec<Vec<u64>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..8)
            .map(|k| s.spawn(move || run_profile(&Fmu::new(&format!("thread-{k}")), k, STEPS)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for k in 0..8 {
        assert!(
            sequential[k] == parallel[k],
            "instance {k}: threads changed the results"
        );
    }
}

/// Two copies of the FMU's shared library (the Linux binary of the archive under test,
/// [`common::archives`]) under new names, so that `dlopen` loads two independent images into
/// this process.
fn shared_library_copies() -> Option<(PathBuf, PathBuf)> {
    let fmu = common::archives().join("Gearbox.fmu");
    let dir = std::env::temp_dir().join(format!("gearbox-two-importers-{}", std::process::id()));
    std::fs::create_dir_all(&dir).ok()?;
    let copies = (dir.join("importer-a.so"), dir.join("importer-b.so"));
    for copy in [&copies.0, &copies.1] {
        let unzipped = std::process::Command::new("unzip")
            .args(["-o", "-q", "-j"])
            .arg(&fmu)
            .arg("binaries/linux64/Gearbox.so")
            .arg("-d")
            .arg(&dir)
            .status()
            .is_ok_and(|s| s.success());
        if !unzipped || std::fs::rename(dir.join("Gearbox.so"), copy).is_err() {
            return None;
        }
    }
    Some(copies)
}

#[test]
fn two_importers_in_one_process() {
    let Some((a, b)) = shared_library_copies() else {
        eprintln!("SKIP: the Linux binary of the test archive could not be unzipped");
        return;
    };
    // SAFETY: the files are FMI 2.0 binaries of this crate.
    let api_a = unsafe { Api::load(a.to_str().unwrap()) }.unwrap();
    let api_b = unsafe { Api::load(b.to_str().unwrap()) }.unwrap();
    assert_ne!(
        api_a.do_step as usize, api_b.do_step as usize,
        "two independent images"
    );
    let linked = Api::linked();
    // three importers, interleaved step by step, each instance with its own logger
    let fs = [
        Fmu::with_api(api_a, "A", true),
        Fmu::with_api(api_b, "B", true),
        Fmu::with_api(linked, "L", true),
        Fmu::with_api(api_a, "A2", false),
    ];
    for f in &fs {
        f.init();
        assert_eq!(
            f.set_reals(&[vr::Q1, vr::Q2], &[96.0 * RATED_Q2, RATED_Q2]),
            OK
        );
    }
    let mut t = 0.0;
    for i in 0..500 {
        for f in &fs {
            assert_eq!(f.step(t, 1e-3), OK);
        }
        if i == 100 {
            // a rejected call on one instance is logged to its own logger only; it ends that
            // instance's run (FMI 2.0 section 2.1.3) until the state taken before is restored
            let saved = fs[1].get_state().unwrap();
            assert_eq!(fs[1].step(123.0, 1e-3), ERROR);
            fs[1].resume(saved);
            assert_eq!(fs[1].free_state(saved), OK);
        }
        t += 1e-3;
        let y0 = fs[0].outputs();
        for f in &fs[1..] {
            assert_eq!(f.outputs(), y0);
        }
    }
    for (f, name) in fs.iter().zip(["A", "B", "L", "A2"]) {
        let msgs = f.rec.messages();
        assert!(
            msgs.iter().all(|m| m.instance == name),
            "{name}: foreign messages"
        );
        let errors = msgs.iter().filter(|m| m.status == ERROR).count();
        // B: the rejected step and the call `resume` makes to see the error state
        assert_eq!(errors, 2 * usize::from(name == "B"), "{name}: {msgs:?}");
        f.assert_clean();
    }
}

/// Two instances with identical history; `bad` is applied to the first only and must be
/// rejected. Each rejection is an fmi2Error, after which the importer restores the FMU state it
/// took before (FMI 2.0 section 2.1.3): `bad` passes each status through the resumer it is
/// given, so that every bad call meets the live instance. Then both go on identically and
/// their outputs stay bit-identical.
fn twin_after(what: &str, setup_bad: impl Fn(&Fmu, &dyn Fn(u32) -> u32) -> Vec<u32>) {
    let a = Fmu::new("victim");
    let b = Fmu::new("twin");
    for f in [&a, &b] {
        assert_eq!(f.setup(0.0), OK);
        assert_eq!(f.enter(), OK);
        assert_eq!(
            f.set_reals(&[vr::Q1, vr::Q2], &[90.0 * RATED_Q2, RATED_Q2]),
            OK
        );
        assert_eq!(f.exit(), OK);
        for i in 0..10 {
            assert_eq!(f.step(f64::from(i) * 1e-3, 1e-3), OK);
        }
    }
    let saved = a.get_state().unwrap();
    let resume = |s: u32| {
        if s == ERROR {
            a.resume(saved);
        }
        s
    };
    let statuses = setup_bad(&a, &resume);
    assert!(statuses.iter().all(|&s| s == ERROR), "{what}: {statuses:?}");
    assert_eq!(a.free_state(saved), OK);
    for i in 10..200 {
        if i == 50 {
            for f in [&a, &b] {
                assert_eq!(f.set_reals(&[vr::Q1], &[100.0 * RATED_Q2]), OK);
            }
        }
        for f in [&a, &b] {
            assert_eq!(f.step(f64::from(i) * 1e-3, 1e-3), OK, "{what}");
        }
        let (ya, yb) = (a.outputs(), b.outputs());
        assert!(
            ya.iter().zip(&yb).all(|(p, q)| p.to_bits() == q.to_bits()),
            "{what}: outputs differ from the twin after step {i}: {ya:?} vs {yb:?}"
        );
    }
    assert_eq!(a.blob(), b.blob(), "{what}: FMU states differ");
    a.assert_clean();
}

#[test]
fn nothing_lost_after_rejected_calls() {
    let t = 10e-3;
    twin_after("NaN input", |f, r| {
        vec![
            r(f.set_reals(&[vr::Q1], &[f64::NAN])),
            r(f.set_reals(&[vr::Q2, vr::Q1], &[1.0, f64::INFINITY])),
        ]
    });
    twin_after("bad parameter", |f, r| {
        vec![
            r(f.set_reals(&[vr::J_ROTOR], &[-1.0])),
            r(f.set_ints(&[vr::MODEL], &[7])),
            r(f.set_bools(&[vr::PRELOAD], &[1])),
        ]
    });
    twin_after("wrong state", |f, r| unsafe {
        vec![
            r((f.api.enter_initialization_mode)(f.c)),
            r((f.api.exit_initialization_mode)(f.c)),
            r((f.api.setup_experiment)(f.c, 0, 0.0, 0.0, 0, 0.0)),
            r((f.api.cancel_step)(f.c)),
        ]
    });
    twin_after("bad value reference", |f, r| {
        vec![
            r(f.set_reals(&[vr::Q1, 4711], &[1.0, 2.0])),
            r(f.set_reals(&[vr::Q2, vr::M], &[1.0, 2.0])),
            r(f.set_ints(&[vr::Q1], &[1])),
        ]
    });
    twin_after("bad step", |f, r| {
        vec![
            r(f.step(t, 0.0)),
            r(f.step(t, -1e-3)),
            r(f.step(t, f64::NAN)),
            r(f.step(t + 1.0, 1e-3)),
            r(f.step(t, 1e307)),
            r(f.step(t, f64::MAX)),
        ]
    });
    twin_after("bad input derivative", |f, r| unsafe {
        vec![r((f.api.set_real_input_derivatives)(
            f.c,
            [vr::Q1, vr::Q2].as_ptr(),
            2,
            [1, 2].as_ptr(),
            [1.0, 1.0].as_ptr(),
        ))]
    });
    twin_after("corrupted state blob", |f, r| {
        let blob = f.blob().unwrap();
        let mut out = Vec::new();
        for at in [0, 20, blob.len() / 2, blob.len() - 1] {
            let mut bad = blob.clone();
            bad[at] ^= 0x5a;
            out.push(r(f.deserialize(&bad).err().unwrap_or(OK)));
            // with a valid checksum the model's own decoder must refuse or accept consistently
        }
        out.push(r(f
            .deserialize(&blob[..blob.len() - 9])
            .err()
            .unwrap_or(OK)));
        out.push(r(f.deserialize(&[]).err().unwrap_or(OK)));
        out
    });
}

#[test]
fn a_saved_state_restores_a_run_bit_for_bit() {
    let f = Fmu::new("restore");
    rated(&f);
    let mut t = 0.0;
    for _ in 0..100 {
        assert_eq!(f.step(t, 1e-3), OK);
        t += 1e-3;
    }
    let s = f.get_state().unwrap();
    let blob = f.serialize(s).unwrap();
    let t0 = t;
    let run = |f: &Fmu| -> Vec<u64> {
        let mut t = t0;
        let mut y = Vec::new();
        for i in 0..300 {
            if i == 100 {
                assert_eq!(f.set_reals(&[vr::Q2], &[0.5 * RATED_Q2]), OK);
            }
            assert_eq!(f.step(t, 1e-3), OK);
            t += 1e-3;
            y.extend(f.outputs().iter().map(|v| v.to_bits()));
        }
        y
    };
    let first = run(&f);
    // rejected calls and a reset in between, then restore
    assert_eq!(f.set_reals(&[vr::Q1], &[f64::NAN]), ERROR);
    assert_eq!(unsafe { (f.api.reset)(f.c) }, OK);
    assert_eq!(f.set_state(s), OK);
    assert_eq!(run(&f), first, "fmi2SetFMUstate");
    // a fresh instance from the serialized bytes
    let g = Fmu::new("restore-2");
    let s2 = g.deserialize(&blob).unwrap();
    assert_eq!(g.set_state(s2), OK);
    assert_eq!(run(&g), first, "fmi2DeSerializeFMUstate");
    assert_eq!(f.free_state(s), OK);
    assert_eq!(g.free_state(s2), OK);
}

fn vm_rss_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap()
}

/// 10,000 instantiate / initialize / step / get+free state / free cycles must not grow the
/// resident set. Runs in a child process (this test binary re-executed), so that the other
/// tests' threads do not disturb the measurement.
#[test]
fn instantiate_free_cycles_do_not_grow_memory() {
    let exe = std::env::current_exe().unwrap();
    let out = std::process::Command::new(exe)
        .args([
            "rss_child",
            "--exact",
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        .env("GEARBOX_RSS_CHILD", "1")
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{text}");
    assert!(text.contains("RSS growth"), "{text}");
    eprintln!(
        "{}",
        text.lines().find(|l| l.contains("RSS growth")).unwrap()
    );
}

#[test]
#[ignore = "child process of instantiate_free_cycles_do_not_grow_memory"]
fn rss_child() {
    if std::env::var_os("GEARBOX_RSS_CHILD").is_none() {
        return;
    }
    let cycle = || {
        let f = Fmu::new("cycle");
        f.init();
        assert_eq!(f.step(0.0, 1e-3), OK);
        let s = f.get_state().unwrap();
        let _ = f.serialize(s).unwrap();
        assert_eq!(f.free_state(s), OK);
        // one state left for fmi2FreeInstance to free
        let _ = f.get_state().unwrap();
    };
    // warm-up: allocator pools, lazily built statics
    for _ in 0..1000 {
        cycle();
    }
    let before = vm_rss_kib();
    for _ in 0..10_000 {
        cycle();
    }
    let after = vm_rss_kib();
    let growth = after.saturating_sub(before);
    println!("RSS growth over 10000 cycles: {growth} KiB (before {before} KiB, after {after} KiB)");
    // One instance with its model, discretisation cache and a snapshot is tens of KiB, so a
    // leak of a single instance per cycle would grow the RSS by hundreds of MiB, and of even
    // 100 bytes per cycle by 1 MiB. 2 MiB leaves room for allocator noise only.
    assert!(growth < 2048, "RSS grew by {growth} KiB over 10000 cycles");
}

/// 10 minutes at rated speed and balanced rated load, h = 1 ms (600,000 steps), through the C
/// ABI, against the model core started with every absolute angle shifted by 1e6 rad: the
/// outputs agree, and δ_sync and M stay at their quasi-static values (M = Q1/i_p).
#[test]
fn ten_minutes_at_rated_speed() {
    let f = Fmu::new("long");
    let (n, q1) = rated(&f);
    let i_p = f.get_reals(&[vr::I_P]).unwrap()[0];
    let m_static = q1 / i_p;
    let y0 = f.outputs();
    let params = gearbox::Parameters {
        omega_rotor_start: 1800.0 * std::f64::consts::PI / 30.0 / n,
        preload: true,
        ..gearbox::Parameters::default()
    };
    let mut shifted = gearbox::Drivetrain::with_inputs(params, [q1, RATED_Q2]).unwrap();
    shifted.reset_state(1e6);
    let (mut max_dm, mut max_dsync, mut max_diff) = (0.0f64, 0.0f64, [0.0f64; 4]);
    let mut t = 0.0;
    for i in 0..600_000u32 {
        assert_eq!(f.step(t, 1e-3), OK);
        shifted.step(1e-3).unwrap();
        t = f64::from(i + 1) * 1e-3;
        if i % 1000 == 999 {
            let y = f.outputs();
            let z = shifted.outputs();
            max_dm = max_dm.max((y[3] - m_static).abs() / m_static);
            max_dsync = max_dsync.max((y[1] - y0[1]).abs());
            for (k, (a, b)) in [
                (y[0], z.delta),
                (y[1], z.delta_sync),
                (y[3], z.m),
                (y[6], z.omega_gen),
            ]
            .iter()
            .enumerate()
            {
                max_diff[k] = max_diff[k].max((a - b).abs() / b.abs().max(1e-30));
            }
        }
    }
    eprintln!(
        "600000 steps: max |M - Q1/i_p|/(Q1/i_p) = {max_dm:e}, max |delta_sync drift| = {max_dsync:e} rad, \
         max rel. difference to the 1e6 rad shifted run (delta, delta_sync, M, omega_gen) = {max_diff:?}"
    );
    assert!(
        (y0[3] - m_static).abs() <= 1e-9 * m_static,
        "M at start {} vs {m_static}",
        y0[3]
    );
    assert!(
        max_dm < 1e-6,
        "M drifts from Q1/i_p by {max_dm:e} (relative)"
    );
    assert!(
        max_dsync <= 1e-12 * y0[1].abs().max(1e-12),
        "delta_sync drifts by {max_dsync:e} rad"
    );
    assert!(
        max_diff.iter().all(|&d| d < 1e-6),
        "shifted run differs: {max_diff:?}"
    );
    let _ = t;
}
