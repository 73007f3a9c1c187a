//! The HTML file: the template with the style, the data, the bundled script (three.js inside)
//! and three.js's license filled in. Nothing in it refers to another file or address.

use crate::encode::{f32_base64, f64_base64, html_text, json_string};
use crate::trace::Trace;
use crate::PageInfo;

const TEMPLATE: &str = include_str!("../web/page.html");
const STYLE: &str = include_str!("../web/style.css");
const SCRIPT: &str = include_str!(env!("BALLBOT_VIEW_JS"));
const THREE_LICENSE: &str = include_str!(env!("BALLBOT_VIEW_THREE_LICENSE"));
const THREE_VERSION: &str = env!("BALLBOT_VIEW_THREE_VERSION");

/// Version of the data the script reads (`format` in the JSON).
const FORMAT: u32 = 1;

fn number(x: f64) -> String {
    // Finite by construction (the trace refuses others); JSON has no NaN.
    if x.is_finite() {
        format!("{x}")
    } else {
        "null".into()
    }
}

/// The JSON the page's script reads from `<script id="ballbot-data">`.
fn data_json(trace: &Trace, info: &PageInfo) -> String {
    let g = &info.geometry;
    let mut s = String::new();
    s.push_str(&format!("{{\"format\":{FORMAT}"));
    s.push_str(&format!(",\"title\":{}", json_string(&info.title)));
    s.push_str(&format!(
        ",\"description\":{}",
        json_string(&info.description)
    ));
    s.push_str(&format!(
        ",\"geometry\":{{\"r_k\":{},\"l\":{},\"r_w\":{},\"alpha\":{},\"beta\":{}}}",
        number(g.r_k),
        number(g.l),
        number(g.r_w),
        number(g.alpha),
        number(g.beta)
    ));
    s.push_str(&format!(
        ",\"fallLimit\":{}",
        number(info.fall_tilt_deg.to_radians())
    ));
    match &trace.fall {
        Some(f) => s.push_str(&format!(
            ",\"fall\":{{\"time\":{},\"x\":{},\"y\":{},\"tilt\":{}}}",
            number(f.time),
            number(f.x),
            number(f.y),
            number(f.tilt)
        )),
        None => s.push_str(",\"fall\":null"),
    }
    s.push_str(&format!(",\"peakTilt\":{}", number(trace.peak_tilt)));
    s.push_str(&format!(
        ",\"rows\":{},\"sourceRows\":{},\"stride\":{}",
        trace.rows(),
        trace.source_rows,
        trace.stride
    ));
    let time = trace.column("time").expect("a required column");
    s.push_str(&format!(",\"time\":\"{}\"", f64_base64(&time)));
    s.push_str(",\"columns\":{");
    let mut first = true;
    for name in trace.selection.names.iter().filter(|n| **n != "time") {
        let col = trace.column(name).expect("a selected column");
        if !first {
            s.push(',');
        }
        first = false;
        s.push_str(&format!("{}:\"{}\"", json_string(name), f32_base64(&col)));
    }
    s.push_str("}}");
    s
}

/// Fills each `{{KEY}}` of the template once, in one pass (a value is never searched for keys).
fn fill(template: &str, values: &[(&str, &str)]) -> String {
    let mut out =
        String::with_capacity(template.len() + values.iter().map(|v| v.1.len()).sum::<usize>());
    let mut rest = template;
    while let Some(start) = rest.find("{{") {
        let end = rest[start..].find("}}").map(|e| start + e);
        let Some(end) = end else { break };
        let key = &rest[start + 2..end];
        match values.iter().find(|(k, _)| *k == key) {
            Some((_, v)) => {
                out.push_str(&rest[..start]);
                out.push_str(v);
            }
            None => out.push_str(&rest[..end + 2]),
        }
        rest = &rest[end + 2..];
    }
    out.push_str(rest);
    out
}

/// The page of `trace`.
pub fn html(trace: &Trace, info: &PageInfo) -> String {
    let title = if info.title.is_empty() {
        "ballbot replay".to_string()
    } else {
        format!("{} - ballbot replay", info.title)
    };
    fill(
        TEMPLATE,
        &[
            ("TITLE", &html_text(&title)),
            ("STYLE", STYLE),
            ("DATA", &data_json(trace, info)),
            ("SCRIPT", SCRIPT),
            ("THREE_VERSION", THREE_VERSION),
            ("THREE_LICENSE", &html_text(THREE_LICENSE)),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fill_replaces_known_keys_once_and_leaves_values_alone() {
        let t = "<a>{{X}}</a>{{Y}}{{unknown}}{{";
        assert_eq!(
            fill(t, &[("X", "{{Y}}"), ("Y", "2")]),
            "<a>{{Y}}</a>2{{unknown}}{{"
        );
    }

    #[test]
    fn the_template_has_every_key_and_the_script_no_address() {
        for key in [
            "TITLE",
            "STYLE",
            "DATA",
            "SCRIPT",
            "THREE_VERSION",
            "THREE_LICENSE",
        ] {
            assert_eq!(
                TEMPLATE.matches(&format!("{{{{{key}}}}}")).count(),
                1,
                "{key}"
            );
        }
        assert!(THREE_LICENSE.contains("Permission is hereby granted"));
        assert!(!THREE_VERSION.is_empty());
        // No loader in the page: the script makes no request (the browser test counts them).
        for word in ["fetch(", "XMLHttpRequest", "importScripts"] {
            assert!(!SCRIPT.contains(word), "{word}");
        }
    }
}
