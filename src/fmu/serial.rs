//! Byte encoding of a [`GearboxFmu`] for `fmi2SerializeFMUstate`: every parameter, the inputs
//! and, once initialized, the time and state. Little-endian, fixed order; the FMI layer adds the
//! header, the GUID and the checksum around it.

use fmi_layer::bytes::{Reader, Writer};

use super::GearboxFmu;
use crate::model::params::{ModelKind, Parameters, SolverKind, SunShaftGeometry};
use crate::Drivetrain;

/// Version of this payload layout.
const PAYLOAD_VERSION: u32 = 1;

/// Encode the instance.
pub fn encode(m: &GearboxFmu) -> Vec<u8> {
    let mut w = Writer(Vec::with_capacity(512));
    w.u32(PAYLOAD_VERSION);
    let p = &m.params;
    w.i32(p.model as i32);
    w.i32(p.solver as i32);
    for z in [
        p.z_planet,
        p.z_ring,
        p.z_sun,
        p.z_4,
        p.z_4p,
        p.z_5,
        p.z_5p,
        p.n_planets,
    ] {
        w.i32(z);
    }
    for v in reals(p) {
        w.f64(v);
    }
    w.bool(p.preload);
    w.bool(m.k_s_from_geometry);
    let g = &m.geometry;
    for v in [g.shear_modulus, g.d, g.d1, g.d2, g.l1, g.l2] {
        w.f64(v);
    }
    for v in m.inputs.iter().chain(&m.slopes) {
        w.f64(*v);
    }
    match &m.sim {
        None => w.bool(false),
        Some(sim) => {
            w.bool(true);
            w.f64(sim.time());
            for v in sim.inputs().iter().chain(&sim.input_slopes()) {
                w.f64(*v);
            }
            let x = sim.state();
            w.u32(x.len() as u32);
            for v in x.iter() {
                w.f64(*v);
            }
        }
    }
    w.0
}

fn reals(p: &Parameters) -> [f64; 21] {
    [
        p.beta,
        p.m_planetary,
        p.m_4,
        p.m_5,
        p.j_rotor,
        p.j_carrier,
        p.j_planet,
        p.j_sun,
        p.j_4,
        p.j_int,
        p.j_5p,
        p.j_gen,
        p.m_planet,
        p.k_lss,
        p.k_s,
        p.k_hss,
        p.k_sp,
        p.k_rp,
        p.k_4,
        p.k_5,
        p.omega_rotor_start,
    ]
}

/// Decode an instance; any malformed, truncated or inconsistent input is an error.
pub fn decode(bytes: &[u8]) -> Result<GearboxFmu, String> {
    let mut r = Reader::new(bytes);
    let version = r.u32("payload version")?;
    if version != PAYLOAD_VERSION {
        return Err(format!(
            "payload version {version}, expected {PAYLOAD_VERSION}"
        ));
    }
    let model = ModelKind::from_code(r.i32("model")?).map_err(|e| e.to_string())?;
    let solver = SolverKind::from_code(r.i32("solver")?).map_err(|e| e.to_string())?;
    let mut z = [0; 8];
    for v in &mut z {
        *v = r.i32("tooth number")?;
    }
    let mut f = [0.0; 21];
    for v in &mut f {
        *v = r.f64("parameter")?;
    }
    let params = Parameters {
        model,
        solver,
        z_planet: z[0],
        z_ring: z[1],
        z_sun: z[2],
        z_4: z[3],
        z_4p: z[4],
        z_5: z[5],
        z_5p: z[6],
        n_planets: z[7],
        beta: f[0],
        m_planetary: f[1],
        m_4: f[2],
        m_5: f[3],
        j_rotor: f[4],
        j_carrier: f[5],
        j_planet: f[6],
        j_sun: f[7],
        j_4: f[8],
        j_int: f[9],
        j_5p: f[10],
        j_gen: f[11],
        m_planet: f[12],
        k_lss: f[13],
        k_s: f[14],
        k_hss: f[15],
        k_sp: f[16],
        k_rp: f[17],
        k_4: f[18],
        k_5: f[19],
        omega_rotor_start: f[20],
        preload: r.bool("preload")?,
        sun_shaft_geometry: None,
    };
    let k_s_from_geometry = r.bool("k_s_from_geometry")?;
    let mut g = [0.0; 6];
    for v in &mut g {
        *v = r.f64("sun-shaft geometry")?;
    }
    let geometry = SunShaftGeometry {
        shear_modulus: g[0],
        d: g[1],
        d1: g[2],
        d2: g[3],
        l1: g[4],
        l2: g[5],
    };
    let mut io = [0.0; 4];
    for v in &mut io {
        *v = r.f64("input")?;
    }
    let mut m = GearboxFmu {
        params,
        k_s_from_geometry,
        geometry,
        inputs: [io[0], io[1]],
        slopes: [io[2], io[3]],
        sim: None,
    };
    if r.bool("initialized")? {
        let time = r.f64("time")?;
        let mut uio = [0.0; 4];
        for v in &mut uio {
            *v = r.f64("input")?;
        }
        let n = r.u32("state length")? as usize;
        if n > 64 {
            return Err(format!("state length {n} is implausible"));
        }
        let mut x = Vec::with_capacity(n);
        for _ in 0..n {
            x.push(r.f64("state")?);
        }
        let mut sim =
            Drivetrain::with_inputs(m.parameters(), m.inputs).map_err(|e| e.to_string())?;
        sim.set_inputs(uio[0], uio[1]).map_err(|e| e.to_string())?;
        sim.set_input_slopes(uio[2], uio[3])
            .map_err(|e| e.to_string())?;
        sim.set_state(&x).map_err(|e| e.to_string())?;
        sim.set_time(time);
        m.sim = Some(sim);
    }
    r.finish()?;
    Ok(m)
}
