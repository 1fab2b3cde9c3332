//! Small widgets shared by the panels: fixed-height message slots (so that an error or a
//! progress bar never moves what is below it), field highlighting, and the record of widget
//! positions that `window.subdepth.state().widgets` reports to the browser test.

/// The red of errors.
pub const ERROR: egui::Color32 = egui::Color32::from_rgb(230, 70, 60);

/// The height of a message slot of `lines` lines of small text.
pub fn slot_height(ui: &egui::Ui, lines: usize) -> f32 {
    let size = small_size(ui);
    (size * 1.3) * lines as f32 + 2.0
}

fn small_size(ui: &egui::Ui) -> f32 {
    ui.style()
        .text_styles
        .get(&egui::TextStyle::Small)
        .map(|f| f.size)
        .unwrap_or(13.0)
}

/// A message slot of a fixed height (`lines` lines): empty, an error (red) or a note. The
/// text wraps and is clipped to the slot; hovering shows it whole. Its accessible name is the
/// text. Always the same size, so nothing below it moves when a message appears.
pub fn message_slot(
    ui: &mut egui::Ui,
    lines: usize,
    message: Option<(&str, bool)>,
) -> egui::Response {
    let w = ui.available_width().max(60.0);
    let h = slot_height(ui, lines);
    let (rect, resp) = ui.allocate_exact_size(egui::vec2(w, h), egui::Sense::hover());
    let Some((text, is_error)) = message else {
        return resp;
    };
    let color = if is_error {
        ERROR
    } else {
        ui.visuals().text_color()
    };
    let font = egui::FontId::proportional(small_size(ui));
    let galley = ui
        .painter()
        .layout(text.to_string(), font, color, rect.width());
    ui.painter()
        .with_clip_rect(rect)
        .galley(rect.min, galley.clone(), color);
    let text = text.to_string();
    resp.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Label, true, &text));
    if galley.size().y > rect.height() + 1.0 {
        resp.on_hover_text(text)
    } else {
        resp
    }
}

/// Outlines a field red when it holds an error.
pub fn mark_error(ui: &egui::Ui, resp: &egui::Response, bad: bool) {
    if bad {
        ui.painter().rect_stroke(
            resp.rect.expand(1.5),
            3.0,
            egui::Stroke::new(2.0, ERROR),
            egui::StrokeKind::Outside,
        );
    }
}

/// Records where a widget is on the screen under a stable name, for
/// `window.subdepth.state().widgets` (the browser test finds widgets there).
pub fn place(name: &str, rect: egui::Rect) {
    crate::api::place(name, [rect.min.x, rect.min.y, rect.width(), rect.height()]);
}

fn touch_screen_id() -> egui::Id {
    egui::Id::unique("subdepth-touch-screen")
}

/// Says whether the page runs on a touch screen (the browser knows before the first touch:
/// `navigator.maxTouchPoints`). egui's default enables drag-to-scroll only once it has seen a
/// touch event, too late for the first swipe, whose press found no scroll area to drag.
pub fn set_touch_screen(ctx: &egui::Context, on: bool) {
    ctx.data_mut(|d| d.insert_temp(touch_screen_id(), on));
}

/// The scroll source of the page's scroll areas: on a touch screen, dragging the content
/// scrolls from the first swipe on ([`set_touch_screen`]); otherwise egui's default.
pub fn scroll_source(ui: &egui::Ui) -> egui::scroll_area::ScrollSource {
    let touch = ui
        .ctx()
        .data(|d| d.get_temp::<bool>(touch_screen_id()))
        .unwrap_or(false);
    egui::scroll_area::ScrollSource {
        drag: if touch {
            egui::scroll_area::DragScroll::Always
        } else {
            egui::scroll_area::DragScroll::OnTouch
        },
        ..Default::default()
    }
}
