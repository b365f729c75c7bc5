//! `documentation/index.html` from the table.

use crate::guid::guid;
use crate::table::Kind;
use crate::table::{causality_name, variability_name};
use crate::Model;

/// Escape text for HTML.
pub fn html_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

fn opt<T: std::fmt::Display>(x: Option<T>) -> String {
    x.map(|x| x.to_string()).unwrap_or_default()
}

/// A self-contained `index.html`: model information, a table of every variable (name,
/// causality, variability, type, start, unit, min, max, description), then
/// [`crate::table::ModelInfo::documentation_html`].
pub fn documentation_html<M: Model>() -> String {
    documentation::<M>("2.0", "GUID")
}

/// The FMI 3.0 archive's `index.html`: as [`documentation_html`], for FMI 3.0.
pub fn documentation_html_fmi3<M: Model>() -> String {
    documentation::<M>("3.0", "Instantiation token")
}

fn documentation<M: Model>(version: &str, token: &str) -> String {
    let info = M::info();
    let e = html_escape;
    let mut h = String::new();
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    h.push_str(&format!("<title>{}</title>\n", e(info.model_name)));
    h.push_str(
        "<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}\
         td,th{border:1px solid #999;padding:2px 6px;text-align:left}th{background:#eee}</style>\n",
    );
    h.push_str("</head>\n<body>\n");
    h.push_str(&format!(
        "<h1>{}</h1>\n<p>{}</p>\n",
        e(info.model_name),
        e(info.description)
    ));
    h.push_str("<table>\n");
    let de = info.default_experiment;
    for (k, v) in [
        (
            "FMI version",
            if info.model_exchange {
                format!("{version}: Co-Simulation and Model Exchange in one archive")
            } else {
                format!("{version}: Co-Simulation")
            },
        ),
        ("Model identifier", info.model_identifier.to_string()),
        (token, guid::<M>()),
        ("Version", info.version.to_string()),
        ("Author", info.author.to_string()),
        (
            "Default experiment",
            format!(
                "{} s to {} s, step {} s",
                de.start_time, de.stop_time, de.step_size
            ),
        ),
        (
            "Can interpolate inputs",
            info.can_interpolate_inputs.to_string(),
        ),
        (
            "Max. output derivative order",
            info.max_output_derivative_order.to_string(),
        ),
    ] {
        h.push_str(&format!("<tr><th>{}</th><td>{}</td></tr>\n", e(k), e(&v)));
    }
    h.push_str("</table>\n<h2>Variables</h2>\n<table>\n<tr><th>Name</th><th>Value reference</th><th>Causality</th>\
                <th>Variability</th><th>Type</th><th>Start</th><th>Unit</th><th>Min</th><th>Max</th><th>Description</th></tr>\n");
    for v in M::variables() {
        let (ty, start, unit, min, max) = match v.kind {
            Kind::Real {
                start,
                unit,
                min,
                max,
            } => ("Real", opt(start), opt(unit), opt(min), opt(max)),
            Kind::Integer { start, min, max } => {
                ("Integer", opt(start), String::new(), opt(min), opt(max))
            }
            Kind::Boolean { start } => (
                "Boolean",
                opt(start),
                String::new(),
                String::new(),
                String::new(),
            ),
            Kind::String { start } => (
                "String",
                start.map(|s| format!("\"{s}\"")).unwrap_or_default(),
                String::new(),
                String::new(),
                String::new(),
            ),
        };
        h.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{ty}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            e(v.name),
            v.value_reference,
            causality_name(v.causality),
            variability_name(v.variability),
            e(&start),
            e(&unit),
            e(&min),
            e(&max),
            e(v.description)
        ));
    }
    h.push_str("</table>\n");
    h.push_str(info.documentation_html);
    h.push_str("\n</body>\n</html>\n");
    h
}
