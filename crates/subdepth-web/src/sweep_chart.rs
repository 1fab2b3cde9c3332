//! The Sweep tab's figures: the rate `D_k0^{1/k0}` with the rate bracket, and the depth,
//! against the swept parameter, with the published values, the page's value and the least
//! rate marked; the read-out of one sample. The values are the core's samples (`f64` only to
//! place them).

use crate::plot::{self, Figure, Series};
use crate::sweep_job::SweepOutput;

/// The two figures of a sweep and what the panel needs to read them.
pub struct Charts {
    /// Rate, bracket and marks.
    pub rate: Figure,
    /// The index of the rate line in `rate.series`.
    pub rate_line: usize,
    /// Depth and marks.
    pub depth: Figure,
    /// The index of the depth line in `depth.series`.
    pub depth_line: usize,
    /// Each sample's parameter as placed on the x axis.
    pub xs: Vec<f64>,
    /// The sentence on the least rate (empty without samples).
    pub least: String,
}

fn vline(label: String, x: f64, (lo, hi): (f64, f64), color: usize) -> Series {
    Series {
        label,
        points: vec![(x, lo), (x, hi)],
        dashed: true,
        color,
    }
}

/// Vertical marks over the range of `series`: the published values and the page's value.
fn marks(series: &mut Vec<Series>, out: &SweepOutput, p: &str, current: &Option<(String, f64)>) {
    let ys: Vec<f64> = series
        .iter()
        .flat_map(|s| s.points.iter().map(|q| q.1))
        .collect();
    let lo = ys.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !lo.is_finite() {
        return;
    }
    for pb in &out.published {
        let tables: Vec<String> = pb.tables.iter().map(|t| t.to_string()).collect();
        series.push(vline(
            format!(
                "published {p} = {} (Tables {})",
                pb.value,
                tables.join(", ")
            ),
            pb.value.value(),
            (lo, hi),
            4,
        ));
    }
    if let Some((text, x)) = current {
        series.push(vline(format!("page's {p} = {text}"), *x, (lo, hi), 6));
    }
}

/// The figures of `out` for the parameter `p`; `current` is the page's value (text, x).
pub fn figures(out: &SweepOutput, p: &str, current: Option<(String, f64)>) -> Charts {
    let k = out.header.k0;
    let mode = out.header.mode.as_str();
    let xs: Vec<f64> = out
        .samples
        .iter()
        .map(|s| s.params.get(p).map_or(f64::NAN, |v| v.value()))
        .collect();
    let br = |f: &dyn Fn(&subdepth_core::rate::RateBracket) -> f64| -> Vec<(f64, f64)> {
        xs.iter()
            .zip(&out.samples)
            .filter_map(|(x, s)| s.bracket.as_ref().map(|b| (*x, f(b))))
            .collect()
    };
    let mut rate = vec![
        Series {
            label: format!("ρ upper: min_k D_k^(1/k) ({mode})"),
            points: br(&|b| b.upper.value()),
            dashed: true,
            color: 2,
        },
        Series {
            label: format!("ρ lower: periodic products ({mode})"),
            points: br(&|b| b.lower.value()),
            dashed: true,
            color: 3,
        },
        // Last of the three, so that it is drawn over the upper bound it often equals.
        Series {
            label: format!("rate D_{k}^(1/{k}) ({mode})"),
            points: xs
                .iter()
                .zip(&out.samples)
                .map(|(x, s)| (*x, s.rate))
                .collect(),
            dashed: false,
            color: 0,
        },
    ];
    let mut depth = vec![Series {
        label: format!("depth, steps ({mode})"),
        points: xs
            .iter()
            .zip(&out.samples)
            .filter_map(|(x, s)| s.steps.map(|n| (*x, n as f64)))
            .collect(),
        dashed: false,
        color: 1,
    }];
    let least_text: Vec<String> = out
        .minimisers
        .iter()
        .filter_map(|&i| out.samples[i].params.get(p).map(|v| v.to_string()))
        .collect();
    marks(&mut rate, out, p, &current);
    rate.push(Series {
        label: format!("least rate at {p} = {}", least_text.join(", ")),
        points: out
            .minimisers
            .iter()
            .map(|&i| (xs[i], out.samples[i].rate))
            .collect(),
        dashed: false,
        color: 5,
    });
    marks(&mut depth, out, p, &current);
    let scheme = crate::export::scheme_name(&subdepth_core::request::SchemeInfo {
        name: out.header.scheme.clone(),
        params: out.header.fixed.clone(),
        a0: Vec::new(),
        a1: Vec::new(),
        arity: 2,
        rules: None,
    });
    let least = out.minimisers.first().map_or(String::new(), |&i| {
        let s = &out.samples[i];
        format!(
            "Least rate among the samples ({mode} mode): {p} = {} with D_{k} = {} (rate ≈ {}).",
            least_text.join(", "),
            s.d,
            crate::export::decimal(s.rate)
        )
    });
    let fig = |title: String, y_label: &str, series: Vec<Series>| Figure {
        title,
        x_label: p.to_string(),
        y_label: y_label.into(),
        log_x: false,
        log_y: false,
        series,
        legend: false,
    };
    Charts {
        rate: fig(
            format!("Rate against {p}: {scheme}, {mode} mode, k0 = {k}"),
            "contraction per step",
            rate,
        ),
        rate_line: 2,
        depth: fig(
            format!(
                "Depth against {p}: β = {}, ε = {}, {mode} mode",
                out.header.beta, out.header.eps
            ),
            "refinement steps",
            depth,
        ),
        depth_line: 0,
        xs,
        least,
    }
}

/// The read-out of sample `i`: its parameter, `D_k0`, rate, bracket and depth, in its mode.
pub fn describe(out: &SweepOutput, p: &str, i: usize) -> String {
    let k = out.header.k0;
    let mode = out.header.mode.as_str();
    let s = &out.samples[i];
    let v = s.params.get(p).map(|v| v.to_string()).unwrap_or_default();
    let bracket = s.bracket.as_ref().map_or(String::new(), |b| {
        format!(
            ", {} ≤ ρ ≤ {}",
            crate::export::decimal(b.lower.value()),
            crate::export::decimal(b.upper.value())
        )
    });
    let depth = match (s.steps, &s.no_depth) {
        (Some(n), _) => format!("{n} steps"),
        (None, Some(why)) => format!("none ({why})"),
        _ => "none".into(),
    };
    format!(
        "{p} = {v} ({mode}): D_{k} = {}, rate ≈ {}{bracket}, depth {depth}",
        s.d,
        crate::export::decimal(s.rate)
    )
}

/// The legend under a chart: one coloured entry per line.
pub fn legend(ui: &mut egui::Ui, fig: &Figure) {
    ui.horizontal_wrapped(|ui| {
        for s in &fig.series {
            let dash = if s.dashed { "- -" } else { "—" };
            ui.label(
                egui::RichText::new(format!("{dash} {}", s.label))
                    .small()
                    .color(plot::line_color(s.color)),
            );
        }
    });
}
