//! documentation/index.html of an FMU: its description and the table of its variables,
//! generated from the same declaration as the XML.

use fmu_export::tooling::fmi2::xml;
use fmu_export::tooling::{
    causality_name, effective_initial, initial_name, type_name, variability_name,
};
use fmu_export::{Initial, ModelInfo};

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn opt(x: Option<f64>) -> String {
    x.map(|v| format!("{v}")).unwrap_or_default()
}

/// The page as HTML text.
pub fn documentation_page(info: &ModelInfo) -> Result<String, String> {
    let guid = xml::guid(info)?;
    let mut kinds = Vec::new();
    if info.model_exchange {
        kinds.push("Model Exchange");
    }
    if info.co_simulation {
        kinds.push("Co-Simulation");
    }
    let e = info.default_experiment;
    let (t0, t1, tol, h) = (e.start, e.stop, e.tolerance, e.step);
    let mut s = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{name}</title>\n\
         <style>body{{font-family:sans-serif;margin:2em}}table{{border-collapse:collapse}}\
         td,th{{border:1px solid #999;padding:2px 6px;text-align:left}}th{{background:#eee}}</style>\n\
         </head>\n<body>\n<h1>{name}</h1>\n<p>{desc}</p>\n<ul>\n<li>FMI 2.0, {kinds}</li>\n\
         <li>Version {ver}, GUID <code>{guid}</code></li>\n<li>Default experiment: {t0} s to {t1} s, \
         tolerance {tol}, step {h} s</li>\n<li>Event indicators: {ni}; directional derivatives: {dd}</li>\n</ul>\n\
         <h2>Variables</h2>\n<table>\n<tr><th>vr</th><th>name</th><th>causality</th><th>variability</th>\
         <th>initial</th><th>type</th><th>unit</th><th>start</th><th>min</th><th>max</th><th>description</th></tr>\n",
        name = esc(info.name),
        desc = esc(info.description),
        kinds = kinds.join(" and "),
        ver = esc(info.version),
        ni = info.event_indicators,
        dd = if info.directional_derivatives { "yes" } else { "no" },
    );
    for (i, v) in info.variables.iter().enumerate() {
        let init = effective_initial(v);
        let start = if init == Some(Initial::Calculated) {
            String::new()
        } else {
            format!("{}", v.start)
        };
        let unit = match (v.unit, v.display_unit) {
            (Some(u), Some(d)) => format!("{u} (shown in {d})"),
            (Some(u), None) => u.to_string(),
            _ => String::new(),
        };
        let mut desc = esc(v.description);
        if let Some(s) = v.derivative_of {
            desc.push_str(&format!(
                " (derivative of <code>{}</code>)",
                esc(info.variables[s].name)
            ));
        }
        s.push_str(&format!(
            "<tr><td>{i}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>\
             <td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            esc(v.name),
            causality_name(v.causality),
            variability_name(v.variability),
            init.map(initial_name).unwrap_or(""),
            type_name(v.ty),
            esc(&unit),
            start,
            opt(v.min),
            opt(v.max),
            desc
        ));
    }
    s.push_str("</table>\n</body>\n</html>\n");
    Ok(s)
}
