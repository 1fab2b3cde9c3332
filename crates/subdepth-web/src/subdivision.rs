//! The subdivision view: the control polygon (drag a point, click empty space to add one,
//! double-click or right-click a point to delete it), the refined levels stepped through or
//! animated, and the core's measurements of each level beside ε. In surface mode, an oblique
//! view of the tensor-product control grid and its refinements.

use web_time::{Duration, Instant};

use crate::adapter::{RefineView, SurfaceView, default_grid, refine_curve, refine_surface};
use crate::app::CalcApp;
use crate::engine::{Engine, EngineRequest, JobKind, JobState, RefineRequest};
use crate::export::decimal;
use crate::help::{Topic, symbol_label};
use crate::model::{Kind, MAX_LEVELS};
use crate::widgets::{message_slot, place};

mod views;

/// Points closer than this (in points) to the pointer are grabbed.
const GRAB: f32 = 18.0;

/// The most control points.
const MAX_POINTS: usize = 64;

type CurveKey = (
    subdepth_core::request::SchemeSpec,
    Vec<[f64; 2]>,
    bool,
    usize,
);
type SurfaceKey = (subdepth_core::request::SchemeSpec, usize);

/// The subdivision view's own state.
#[derive(Default)]
pub struct SubdivisionState {
    /// The point being dragged.
    pub dragging: Option<usize>,
    /// The point selected (for the Delete button).
    pub selected: Option<usize>,
    /// The view: centre x, centre y and span; fitted once, kept until "Fit view".
    pub view: Option<[f64; 3]>,
    /// The level shown (None: the deepest).
    pub shown: Option<usize>,
    /// Animating the levels, since when.
    pub animate: Option<Instant>,
    /// The user has edited the points (β from the polygon is then switched on, once).
    pub edited: bool,
    curve: Option<(CurveKey, Result<RefineView, String>)>,
    surface: Option<(SurfaceKey, Result<SurfaceView, String>)>,
    /// A refinement too large for one frame, computing in a worker: its key and size.
    pending: Option<(CurveKey, usize)>,
    /// The worker for those (started at the first large refinement).
    engine: Option<Engine>,
}

/// A refinement of at most this many points (all levels) is computed in the frame that needs
/// it, so dragging a point redraws at once; a larger one goes to a worker, and the view
/// shows the last one until it is done (a closed pentagon at 8 levels: 2 555 points binary,
/// 49 205 ternary, 436 905 quaternary).
pub const FRAME_POINTS: usize = 20_000;

/// The points of levels `0..=levels` of `n` control points refined by an `m`-ary scheme, at
/// most (a closed polygon has exactly `n m^k` at level `k`; an open one fewer).
pub fn refined_points(n: usize, m: usize, levels: usize) -> usize {
    let mut level = n;
    let mut total = n;
    for _ in 0..levels {
        level = level.saturating_mul(m);
        total = total.saturating_add(level);
    }
    total
}

/// Tells `state()` what the view refined (points per level, or the error).
fn publish(r: &Result<RefineView, String>) {
    crate::api::publish_subdivision(match r {
        Ok(v) => crate::api::SubdivisionShown {
            points: v.levels.iter().map(Vec::len).collect(),
            error: None,
        },
        Err(e) => crate::api::SubdivisionShown {
            points: Vec::new(),
            error: Some(e.clone()),
        },
    });
}

/// Rounds a coordinate to 3 decimals, so that the permalink stays short and exact.
fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// Where a new point at `w` goes: after the end of the segment nearest to it.
fn insert_index(pts: &[[f64; 2]], closed: bool, w: [f64; 2]) -> usize {
    let seg = |a: [f64; 2], b: [f64; 2]| {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l = dx * dx + dy * dy;
        let t = if l > 0.0 {
            (((w[0] - a[0]) * dx + (w[1] - a[1]) * dy) / l).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (px, py) = (a[0] + t * dx - w[0], a[1] + t * dy - w[1]);
        px * px + py * py
    };
    let n = pts.len();
    let edges = if closed { n } else { n.saturating_sub(1) };
    let best = (0..edges)
        .map(|i| (i, seg(pts[i], pts[(i + 1) % n])))
        .min_by(|a, b| a.1.total_cmp(&b.1));
    match best {
        Some((i, d)) => {
            // Open polygon: beyond an end, extend at that end.
            if !closed {
                let d0 = (pts[0][0] - w[0]).powi(2) + (pts[0][1] - w[1]).powi(2);
                let dn = (pts[n - 1][0] - w[0]).powi(2) + (pts[n - 1][1] - w[1]).powi(2);
                if d0 <= d && i == 0 {
                    return 0;
                }
                if dn <= d && i == edges - 1 {
                    return n;
                }
            }
            i + 1
        }
        None => n,
    }
}

impl CalcApp {
    pub(crate) fn subdivision_ui(&mut self, ui: &mut egui::Ui) {
        self.levels_row(ui);
        match self.settings.kind {
            Kind::Curve => self.curve_view(ui),
            Kind::Surface => self.surface_view(ui),
        }
    }

    /// Levels: how many to refine (− / +), which one to show (◀ ▶), Animate.
    fn levels_row(&mut self, ui: &mut egui::Ui) {
        let levels = self.settings.levels;
        ui.horizontal_wrapped(|ui| {
            ui.label(format!("Levels: {levels}"));
            if ui
                .add_enabled(levels > 0, egui::Button::new("−"))
                .on_hover_text("one level fewer")
                .clicked()
            {
                self.settings.levels -= 1;
            }
            if ui
                .add_enabled(levels < MAX_LEVELS, egui::Button::new("+"))
                .on_hover_text("one level more")
                .clicked()
            {
                self.settings.levels += 1;
            }
            let deepest = self.settings.levels;
            let mut shown = self.sub.shown.unwrap_or(deepest).min(deepest);
            ui.separator();
            ui.label(format!("showing level {shown}"));
            if ui
                .add_enabled(shown > 0, egui::Button::new("< Previous"))
                .on_hover_text("previous level")
                .clicked()
            {
                shown -= 1;
                self.sub.shown = Some(shown);
                self.sub.animate = None;
            }
            if ui
                .add_enabled(shown < deepest, egui::Button::new("Next >"))
                .on_hover_text("next level")
                .clicked()
            {
                self.sub.shown = Some(shown + 1);
                self.sub.animate = None;
            }
            let mut on = self.sub.animate.is_some();
            if ui.toggle_value(&mut on, "Animate").changed() {
                self.sub.animate = on.then(Instant::now);
            }
        });
        if let Some(t0) = self.sub.animate {
            let step = (t0.elapsed().as_millis() / 800) as usize;
            self.sub.shown = Some(step % (self.settings.levels + 1));
            ui.ctx().request_repaint_after(Duration::from_millis(100));
        }
    }

    fn curve_view(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.checkbox(&mut self.settings.closed, "closed polygon");
            ui.checkbox(
                &mut self.settings.beta_from_polygon,
                "use this polygon's β for the depth table",
            );
        });
        ui.horizontal_wrapped(|ui| {
            let del = ui.add_enabled(
                self.sub.selected.is_some() && self.settings.polygon.len() > 2,
                egui::Button::new("Delete point"),
            );
            if del.clicked()
                && let Some(i) = self.sub.selected.take()
                && i < self.settings.polygon.len()
            {
                self.settings.polygon.remove(i);
                self.points_edited();
            }
            if ui.button("Fit view").clicked() {
                self.sub.view = None;
            }
            if ui.button("Reset polygon").clicked() {
                self.settings.polygon = crate::model::default_polygon();
                self.sub.view = None;
                self.sub.selected = None;
            }
        });
        ui.small("Drag a point; click empty space to add one; double-click (or right-click) a point to delete it.");
        let w = ui.available_width().clamp(200.0, 1000.0);
        let h = (w * 0.62).clamp(220.0, 480.0);
        let (rect, resp) = ui.allocate_exact_size(egui::vec2(w, h), egui::Sense::click_and_drag());
        place("subdivision", rect);
        let painter = ui.painter_at(rect);
        let visuals = ui.visuals().clone();
        painter.rect_filled(rect, 4.0, visuals.extreme_bg_color);
        let pts = self.settings.polygon.clone();
        let view = match self.sub.view {
            Some(v) => v,
            None => {
                let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
                for p in &pts {
                    for d in 0..2 {
                        lo[d] = lo[d].min(p[d]);
                        hi[d] = hi[d].max(p[d]);
                    }
                }
                let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-6) * 1.3;
                let v = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0, span];
                self.sub.view = Some(v);
                v
            }
        };
        let scale = (rect.width().min(rect.height()) as f64) / view[2];
        let to_screen = |p: [f64; 2]| {
            rect.center()
                + egui::vec2(
                    ((p[0] - view[0]) * scale) as f32,
                    (-(p[1] - view[1]) * scale) as f32,
                )
        };
        let to_world = |q: egui::Pos2| {
            let d = q - rect.center();
            [view[0] + d.x as f64 / scale, view[1] - d.y as f64 / scale]
        };
        // The refinement, from the core, cached by its inputs.
        let spec = self.settings.scheme_spec();
        let key = (
            spec.clone(),
            pts.clone(),
            self.settings.closed,
            self.settings.levels,
        );
        let size = refined_points(pts.len(), self.settings.arity(), self.settings.levels);
        if self.sub.curve.as_ref().map(|c| &c.0) != Some(&key) && size > FRAME_POINTS {
            self.refine_in_worker(ui.ctx(), &key, size);
        } else if self.sub.curve.as_ref().map(|c| &c.0) != Some(&key) {
            if let Some(e) = self.sub.engine.as_mut() {
                e.cancel(JobKind::View);
            }
            self.sub.pending = None;
            let pf: Vec<Vec<f64>> = pts.iter().map(|p| p.to_vec()).collect();
            let r = refine_curve(&spec, &pf, self.settings.closed, self.settings.levels);
            publish(&r);
            self.sub.curve = Some((key, r));
        }
        // While a worker refines, the last refinement stays drawn (none yet: a note instead).
        let refined = match self.sub.curve.as_ref() {
            Some(c) => c.1.clone(),
            None => Err(format!("Refining {size} points in a worker …")),
        };
        let shown = self.sub.shown.unwrap_or(self.settings.levels);
        match &refined {
            Ok(v) => {
                let n = v.levels.len().max(1);
                for (k, level) in v.levels.iter().enumerate().skip(1) {
                    if k > shown {
                        break;
                    }
                    let t = k as f32 / n as f32;
                    let current = k == shown.min(v.levels.len() - 1);
                    let color = egui::Color32::from_rgb(
                        (60.0 + 180.0 * t) as u8,
                        (120.0 + 60.0 * t) as u8,
                        (230.0 - 150.0 * t) as u8,
                    )
                    .gamma_multiply(if current { 1.0 } else { 0.35 });
                    let mut line: Vec<egui::Pos2> = level
                        .iter()
                        .filter(|p| p.len() >= 2)
                        .map(|p| to_screen([p[0], p[1]]))
                        .collect();
                    if self.settings.closed
                        && let Some(&f) = line.first()
                    {
                        line.push(f);
                    }
                    let width = if current { 2.5 } else { 1.0 };
                    painter.add(egui::Shape::line(line, egui::Stroke::new(width, color)));
                }
            }
            Err(e) => {
                painter.text(
                    rect.left_top() + egui::vec2(8.0, 8.0),
                    egui::Align2::LEFT_TOP,
                    e,
                    egui::FontId::proportional(13.0),
                    crate::widgets::ERROR,
                );
            }
        }
        let fg = visuals.text_color();
        let mut ctrl: Vec<egui::Pos2> = pts.iter().map(|p| to_screen(*p)).collect();
        if self.settings.closed
            && let Some(&f) = ctrl.first()
        {
            ctrl.push(f);
        }
        painter.add(egui::Shape::dashed_line(
            &ctrl,
            egui::Stroke::new(1.0, fg),
            6.0,
            4.0,
        ));
        for (i, p) in pts.iter().enumerate() {
            let at = to_screen(*p);
            let r = if self.sub.dragging == Some(i) {
                7.0
            } else {
                5.5
            };
            painter.circle_filled(at, r, egui::Color32::from_rgb(230, 120, 40));
            if self.sub.selected == Some(i) {
                painter.circle_stroke(at, 10.0, egui::Stroke::new(2.0, fg));
            }
        }
        // Interactions: the view never re-fits by itself, so a point stays under the cursor.
        let near = |pos: egui::Pos2| {
            pts.iter()
                .enumerate()
                .map(|(i, p)| (i, to_screen(*p).distance(pos)))
                .filter(|(_, d)| *d < GRAB)
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(i, _)| i)
        };
        if resp.drag_started()
            && let Some(pos) = resp.interact_pointer_pos()
        {
            self.sub.dragging = near(pos);
            if self.sub.dragging.is_some() {
                self.sub.selected = self.sub.dragging;
            }
        }
        if resp.dragged()
            && let (Some(i), Some(pos)) = (self.sub.dragging, resp.interact_pointer_pos())
            && i < self.settings.polygon.len()
        {
            let w = to_world(pos);
            self.settings.polygon[i] = [round3(w[0]), round3(w[1])];
            self.points_edited();
        }
        if resp.drag_stopped() {
            self.sub.dragging = None;
        }
        let min_points = if self.settings.closed { 3 } else { 2 };
        if (resp.double_clicked() || resp.secondary_clicked())
            && let Some(pos) = resp.interact_pointer_pos()
            && let Some(i) = near(pos)
            && self.settings.polygon.len() > min_points
        {
            self.settings.polygon.remove(i);
            self.sub.selected = None;
            self.points_edited();
        } else if resp.clicked()
            && let Some(pos) = resp.interact_pointer_pos()
        {
            match near(pos) {
                Some(i) => self.sub.selected = Some(i),
                None if self.settings.polygon.len() < MAX_POINTS => {
                    let w = to_world(pos);
                    let w = [round3(w[0]), round3(w[1])];
                    let i = insert_index(&self.settings.polygon, self.settings.closed, w);
                    self.settings.polygon.insert(i, w);
                    self.sub.selected = Some(i);
                    self.points_edited();
                }
                None => {}
            }
        }
        if let Some((_, n)) = &self.sub.pending {
            let note = format!(
                "Refining {n} points in a worker; the drawing is of the last refinement until it is done."
            );
            message_slot(ui, 1, Some((&note, false)));
        }
        if let Ok(v) = &refined {
            if let Some(s) = &v.short {
                message_slot(ui, 2, Some((&format!("Fewer levels drawn: {s}"), false)));
            }
            let m = v.measure.clone();
            self.measurements_ui(ui, &m);
        }
    }

    /// Sends the refinement `key` (of `size` points) to the view's worker, unless it is the one
    /// computing, and takes the worker's result when it is done. A new key replaces (cancels)
    /// the one computing, so dragging a point never queues refinements.
    fn refine_in_worker(&mut self, ctx: &egui::Context, key: &CurveKey, size: usize) {
        let engine = self.sub.engine.get_or_insert_with(|| Engine::with_lanes(1));
        if self.sub.pending.as_ref().map(|p| &p.0) != Some(key) {
            let (scheme, pts, closed, levels) = key.clone();
            engine.restart(EngineRequest::View(RefineRequest {
                scheme,
                points: pts.iter().map(|p| p.to_vec()).collect(),
                closed,
                levels,
            }));
            self.sub.pending = Some((key.clone(), size));
        }
        if engine.poll() {
            ctx.request_repaint();
        }
        let result = match engine.state(JobKind::View) {
            JobState::Done(out) => out
                .view()
                .cloned()
                .ok_or_else(|| "unexpected result".to_string()),
            JobState::Failed(e) => Err(e.clone()),
            _ => {
                ctx.request_repaint_after(Duration::from_millis(100));
                return;
            }
        };
        publish(&result);
        self.sub.curve = Some((key.clone(), result));
        self.sub.pending = None;
        ctx.request_repaint();
    }

    /// The first edit of the points switches "use this polygon's β" on (once: the user may
    /// switch it off again).
    fn points_edited(&mut self) {
        if !self.sub.edited {
            self.sub.edited = true;
            self.settings.beta_from_polygon = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn new_points_go_on_the_nearest_edge() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert_eq!(insert_index(&sq, true, [0.5, -0.1]), 1);
        assert_eq!(insert_index(&sq, true, [-0.1, 0.5]), 4, "the closing edge");
        assert_eq!(
            insert_index(&sq, false, [-0.1, 1.2]),
            4,
            "past the open end"
        );
        assert_eq!(
            insert_index(&sq, false, [-0.2, -0.1]),
            0,
            "before the open start"
        );
    }
}
