//! What both versions' `modelDescription.xml` share, element for element: the unit definitions,
//! log categories and default experiment (the same schema in FMI 2.0 and 3.0), and how numbers
//! are written. The version-specific writers ([`crate::fmi2::xml`], [`crate::fmi3::xml`]) embed
//! these elements.

use serde::Serialize;

use crate::logging::CATEGORIES;
use crate::table::{Causality, Initial, Variable};
use crate::Model;

/// A Real as the XML writes it: the shortest text that reads back to the same bits.
pub(crate) fn real(x: f64) -> String {
    format!("{x:?}")
}

#[derive(Serialize)]
pub(crate) struct UnitDefinitions {
    #[serde(rename = "Unit")]
    pub(crate) units: Vec<Unit>,
}

#[derive(Serialize)]
pub(crate) struct Unit {
    #[serde(rename = "@name")]
    pub(crate) name: &'static str,
    #[serde(rename = "BaseUnit")]
    pub(crate) base_unit: BaseUnit,
}

#[derive(Serialize)]
pub(crate) struct BaseUnit {
    #[serde(rename = "@kg", skip_serializing_if = "Option::is_none")]
    pub(crate) kg: Option<i32>,
    #[serde(rename = "@m", skip_serializing_if = "Option::is_none")]
    pub(crate) m: Option<i32>,
    #[serde(rename = "@s", skip_serializing_if = "Option::is_none")]
    pub(crate) s: Option<i32>,
    #[serde(rename = "@A", skip_serializing_if = "Option::is_none")]
    pub(crate) a: Option<i32>,
    #[serde(rename = "@K", skip_serializing_if = "Option::is_none")]
    pub(crate) k: Option<i32>,
    #[serde(rename = "@rad", skip_serializing_if = "Option::is_none")]
    pub(crate) rad: Option<i32>,
    #[serde(rename = "@factor", skip_serializing_if = "Option::is_none")]
    pub(crate) factor: Option<String>,
}

#[derive(Serialize)]
pub(crate) struct LogCategories {
    #[serde(rename = "Category")]
    pub(crate) categories: Vec<LogCategory>,
}

#[derive(Serialize)]
pub(crate) struct LogCategory {
    #[serde(rename = "@name")]
    pub(crate) name: &'static str,
    #[serde(rename = "@description")]
    pub(crate) description: &'static str,
}

#[derive(Serialize)]
pub(crate) struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    pub(crate) start_time: String,
    #[serde(rename = "@stopTime")]
    pub(crate) stop_time: String,
    #[serde(rename = "@stepSize")]
    pub(crate) step_size: String,
}

/// The `initial` attribute of `v` (both schemas spell it alike; inputs carry none).
pub(crate) fn initial_attribute(v: &Variable) -> Option<&'static str> {
    if v.causality == Causality::Input {
        return None;
    }
    v.initial.map(|i| match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    })
}

/// `<UnitDefinitions>` of `M`, `None` when it uses no units.
pub(crate) fn unit_definitions<M: Model>() -> Option<UnitDefinitions> {
    let nz = |x: i32| (x != 0).then_some(x);
    let units: Vec<Unit> = M::info()
        .units
        .iter()
        .map(|u| Unit {
            name: u.name,
            base_unit: BaseUnit {
                kg: nz(u.kg),
                m: nz(u.m),
                s: nz(u.s),
                a: nz(u.a),
                k: nz(u.k),
                rad: nz(u.rad),
                factor: (u.factor != 1.0).then(|| real(u.factor)),
            },
        })
        .collect();
    (!units.is_empty()).then_some(UnitDefinitions { units })
}

/// `<LogCategories>`: the layer's categories.
pub(crate) fn log_categories() -> LogCategories {
    LogCategories {
        categories: CATEGORIES
            .iter()
            .map(|&(name, description)| LogCategory { name, description })
            .collect(),
    }
}

/// `<DefaultExperiment>` of `M`.
pub(crate) fn default_experiment<M: Model>() -> DefaultExperiment {
    let de = M::info().default_experiment;
    DefaultExperiment {
        start_time: real(de.start_time),
        stop_time: real(de.stop_time),
        step_size: real(de.step_size),
    }
}
