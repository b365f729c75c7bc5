//! `Controller.fmu`'s String parameters through the Rust `fmi` crate, an importer independent of
//! this project: the FMI 2.0 and FMI 3.0 archives in `target/fmu/` (built by
//! `cargo run --release -p fmu-build`; without them these tests say so and return, as the
//! ROSCO tests of `discon.rs` do without the venv).

use std::ffi::CString;
use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation as _, Common as _, Fmi3Model as _, GetSet as _};
use fmi::traits::FmiImport;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn archive(rel: &str) -> Option<PathBuf> {
    let p = root().join("target/fmu").join(rel);
    if p.is_file() {
        Some(p)
    } else {
        eprintln!(
            "skipped: {} missing (cargo run --release -p fmu-build)",
            p.display()
        );
        None
    }
}

fn discon_in() -> CString {
    let p = std::fs::canonicalize(root().join("controller/DISCON.IN")).unwrap();
    CString::new(p.to_str().unwrap()).unwrap()
}

#[test]
fn fmi2_the_parameter_file_round_trips_and_is_fixed_after_initialization() {
    let Some(p) = archive("Controller.fmu") else {
        return;
    };
    let imp: Fmi2Import = fmi::import::from_path(p).expect("the fmi crate imports Controller.fmu");
    let vr = |name: &str| {
        imp.model_description()
            .get_model_variables()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"))
            .value_reference
    };
    let (infile, calls) = (vr("discon_infile"), vr("calls"));
    let mut inst = imp
        .instantiate_cs("controller-importer", false, false)
        .expect("fmi2Instantiate");
    let mut got = [CString::default()];
    inst.get_string(&[infile], &mut got).unwrap();
    assert_eq!(got[0].to_str().unwrap(), "", "start value");
    let path = discon_in();
    inst.set_string(&[infile], std::slice::from_ref(&path))
        .unwrap();
    inst.get_string(&[infile], &mut got).unwrap();
    assert_eq!(got[0], path);
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode()
        .expect("ROSCO starts with the file named by the parameter");
    inst.do_step(0.0, 0.01, true).unwrap();
    inst.do_step(0.01, 0.01, true).unwrap();
    let mut n = [0];
    inst.get_integer(&[calls], &mut n).unwrap();
    assert_eq!(n[0], 2);
    // a fixed parameter after initialization: refused, unchanged
    let other = CString::new("/elsewhere/DISCON.IN").unwrap();
    assert!(inst.set_string(&[infile], &[other]).is_err());
    inst.get_string(&[infile], &mut got).unwrap();
    assert_eq!(got[0], path);
    // the refusal ended the run: state Error (FMI 2.0 section 2.1.3) refuses fmi2Terminate
    assert!(inst.terminate().is_err());
}

/// The attributes of `<Float64>` the `fmi` crate 0.8 reads; it refuses the element with any
/// other (e.g. `unit`), though the FMI 3.0 schema allows them (as in `tests/importer_fmi3.rs`).
const KNOWN_FLOAT_ATTRIBUTES: [&str; 10] = [
    "name",
    "valueReference",
    "description",
    "causality",
    "variability",
    "declaredType",
    "start",
    "initial",
    "min",
    "max",
];

/// `xml` with the `<Float64>` attributes the `fmi` crate does not know removed; String
/// variables are left exactly as written.
fn for_the_fmi_crate(xml: &str) -> String {
    let mut out = String::with_capacity(xml.len());
    let mut rest = xml;
    while let Some(i) = rest.find("<Float64 ") {
        out.push_str(&rest[..i + 9]);
        rest = &rest[i + 9..];
        let end = rest.find('>').expect("end of the element");
        let mut tag = &rest[..end];
        while let Some(eq) = tag.find("=\"") {
            let name = tag[..eq].trim();
            let close = eq + 2 + tag[eq + 2..].find('"').expect("closing quote");
            if KNOWN_FLOAT_ATTRIBUTES.contains(&name) {
                out.push_str(&tag[..=close]);
            }
            tag = &tag[close + 1..];
        }
        out.push_str(tag);
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

fn import3(p: &Path) -> Fmi3Import {
    let dir = tempfile::Builder::new()
        .prefix("controller-fmi3-import")
        .tempdir()
        .unwrap();
    zip::ZipArchive::new(std::fs::File::open(p).unwrap())
        .and_then(|mut z| z.extract(dir.path()))
        .expect("unpack the FMI 3.0 archive");
    let xml = std::fs::read_to_string(dir.path().join("modelDescription.xml")).unwrap();
    Fmi3Import::new(dir, &for_the_fmi_crate(&xml)).expect("the fmi crate reads the description")
}

#[test]
fn fmi3_the_parameter_file_round_trips_and_a_missing_one_fails_initialization() {
    let Some(p) = archive("fmi3/Controller.fmu") else {
        return;
    };
    let imp = import3(&p);
    let vr = |name: &str| {
        imp.model_description()
            .model_variables
            .find_by_name(name)
            .unwrap_or_else(|| panic!("no variable {name}"))
            .value_reference()
    };
    let (infile, calls) = (vr("discon_infile"), vr("calls"));
    let run = |path: &CString| -> Result<i32, String> {
        let mut inst = imp
            .instantiate_cs("controller-fmi3", false, false, false, false, &[])
            .map_err(|e| format!("{e:?}"))?;
        inst.set_string(&[infile], std::slice::from_ref(path))
            .map_err(|e| format!("set: {e:?}"))?;
        let mut got = [CString::default()];
        inst.get_string(&[infile], &mut got)
            .map_err(|e| format!("get: {e:?}"))?;
        assert_eq!(&got[0], path);
        inst.enter_initialization_mode(None, 0.0, None)
            .map_err(|e| format!("enter: {e:?}"))?;
        inst.exit_initialization_mode()
            .map_err(|e| format!("exit: {e:?}"))?;
        let (mut event, mut term, mut early, mut last) = (false, false, false, 0.0);
        inst.do_step(
            0.0, 0.01, true, &mut event, &mut term, &mut early, &mut last,
        )
        .map_err(|e| format!("step: {e:?}"))?;
        let mut n = [0];
        inst.get_int32(&[calls], &mut n)
            .map_err(|e| format!("calls: {e:?}"))?;
        Ok(n[0])
    };
    assert_eq!(run(&discon_in()), Ok(1));
    let missing = CString::new("/nonexistent/DISCON.IN").unwrap();
    let e = run(&missing).unwrap_err();
    assert!(e.starts_with("exit:"), "{e}");
}
