//! Tests of the engine (`crate::engine`).

use super::repaint::wakes;
use super::*;
use subdepth_core::Mode;
use subdepth_core::depth_request::DepthRequest;
use subdepth_core::request::SchemeSpec;
use subdepth_core::verify::VerifyRequest;

use crate::worker::{Update, WireState};

fn constants(json: &str) -> EngineRequest {
    EngineRequest::Constants(serde_json::from_str(json).unwrap())
}

#[test]
fn runs_and_streams_rows_on_this_thread() {
    let mut e = Engine::on_this_thread(Duration::from_millis(1));
    assert_eq!(e.state(JobKind::Constants), &JobState::Idle);
    let req = constants(r#"{"scheme": "dlm3", "k0": 17}"#);
    assert!(e.submit(req.clone()));
    assert!(e.state(JobKind::Constants).is_running());
    let mut saw_partial = false;
    let mut saw_eta = false;
    while e.poll() {
        if let JobState::Running(p) = e.state(JobKind::Constants) {
            saw_eta |= p.eta.is_some();
            if let Some(out) = &p.partial {
                assert_eq!(out.constants().unwrap().curve.len(), 12);
                saw_partial = true;
            }
        }
    }
    assert!(saw_partial);
    let _ = saw_eta; // depends on the machine's speed
    let EngineRequest::Constants(r) = &req else {
        unreachable!()
    };
    let direct = r.run().unwrap();
    assert_eq!(
        e.state(JobKind::Constants).done().unwrap().constants(),
        Some(&direct)
    );
    // The same request again changes nothing.
    assert!(!e.submit(req));
    assert!(!e.poll());
}

#[test]
fn cancel_keeps_the_finished_rows_and_a_new_request_restarts() {
    let mut e = Engine::on_this_thread(Duration::from_millis(2));
    let req = constants(r#"{"scheme": "dlm3", "k0": 20, "mode": "paper"}"#);
    e.submit(req.clone());
    // Until the k0 = 12 rows are in.
    while e.state(JobKind::Constants).shown().is_none() {
        e.poll();
    }
    e.cancel(JobKind::Constants);
    let JobState::Cancelled(Some(rows)) = e.state(JobKind::Constants) else {
        panic!("{:?}", e.state(JobKind::Constants));
    };
    assert_eq!(rows.constants().unwrap().k0, 12);
    assert!(!e.busy());
    assert!(!e.poll());
    // Submitting the cancelled request again does not restart it; a changed one does.
    assert!(!e.submit(req.clone()));
    assert!(e.submit(constants(r#"{"scheme": "chaikin", "k0": 3}"#)));
    e.run_until_idle();
    let done = e.state(JobKind::Constants).done().unwrap();
    assert_eq!(
        done.constants().unwrap().scheme.name.as_deref(),
        Some("chaikin")
    );
}

#[test]
fn depth_modes_are_separate_jobs_and_refusals_are_messages() {
    let mut e = Engine::new();
    let depth = |mode: &str, eps: &str| {
        EngineRequest::Depth(
            serde_json::from_str(&format!(
                r#"{{"scheme": "chaikin", "beta": "1/10", "eps": ["{eps}"], "k0": 4, "mode": "{mode}"}}"#
            ))
            .unwrap(),
        )
    };
    e.submit(depth("sound", "1e-3"));
    e.submit(depth("paper", "1e-3"));
    e.submit(constants(r#"{"scheme": "chaikin", "k0": 99}"#));
    // The refusal is there at once, with the core's message.
    assert!(
        e.state(JobKind::Constants)
            .error()
            .is_some_and(|m| m.contains("k0 must be between 1 and 22"))
    );
    e.run_until_idle();
    for mode in [Mode::Sound, Mode::Paper] {
        let r = e
            .state(JobKind::Depth(mode))
            .done()
            .unwrap()
            .depth()
            .unwrap();
        assert_eq!(r.mode, mode);
        assert_eq!(r.rows.len(), 4);
    }
    e.submit(depth("sound", "0"));
    assert!(
        e.state(JobKind::Depth(Mode::Sound))
            .error()
            .is_some_and(|m| m.contains("ε must be positive")),
        "{:?}",
        e.state(JobKind::Depth(Mode::Sound))
    );
    // The paper table is untouched.
    assert!(e.state(JobKind::Depth(Mode::Paper)).done().is_some());
}

#[test]
fn which_messages_wake_the_page() {
    let progress =
        r#"[{"kind":"constants","id":3,"state":{"running":{"fraction":0.25,"partial":null}}}]"#;
    assert!(!wakes(progress));
    for m in [
        r#"[{"kind":"constants","id":3,"state":{"running":{"fraction":0.25,"partial":{"constants":{}}}}}]"#,
        r#"[{"kind":"constants","id":3,"state":{"done":{"output":{},"text":null}}}]"#,
        r#"[{"kind":"constants","id":3,"state":{"failed":{"message":"x"}}}]"#,
        r#"[{"kind":"constants","id":3,"state":"cancelled"}]"#,
    ] {
        assert!(wakes(m), "{m}");
    }
    // The real shapes.
    let u = Update {
        kind: JobKind::Constants,
        id: 3,
        state: WireState::Running {
            fraction: 0.25,
            partial: None,
        },
    };
    assert_eq!(serde_json::to_string(&[u]).unwrap(), progress);
}

#[test]
fn refine_and_verify() {
    let mut e = Engine::new();
    let spec = SchemeSpec {
        scheme: Some("chaikin".into()),
        ..Default::default()
    };
    e.submit(EngineRequest::Refine(RefineRequest {
        scheme: spec.clone(),
        points: vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![0.0, 1.0]],
        closed: true,
        levels: 3,
    }));
    e.submit(EngineRequest::Verify(VerifyRequest {
        scheme: SchemeSpec {
            scheme: Some("dlm3".into()),
            ..Default::default()
        },
        k0: Some(4),
        ..Default::default()
    }));
    e.run_until_idle();
    let r = e.state(JobKind::Refine).done().unwrap().refine().unwrap();
    assert_eq!(
        r.levels.iter().map(Vec::len).collect::<Vec<_>>(),
        [3, 6, 12, 24]
    );
    assert!(r.rows[0].step_norm.unwrap() <= r.rows[0].step_bound + 1e-12);
    let JobState::Done(JobOutput::Verify(text)) = e.state(JobKind::Verify) else {
        panic!("{:?}", e.state(JobKind::Verify));
    };
    let v: serde_json::Value = serde_json::from_str(text).unwrap();
    // Table 1's D_4 = 1079/2048 is not an upper bound (a polygon reaches 39/64).
    assert_eq!(v["curve"][3]["paper_is_bound"], false);
}

fn depth_request(json: &str) -> DepthRequest {
    serde_json::from_str(json).unwrap()
}

/// Polls until idle; the depth states seen while running.
fn run_watching(e: &mut Engine, kind: JobKind) -> Vec<JobState> {
    let mut seen = Vec::new();
    while e.busy() {
        e.poll();
        if e.state(kind).is_running() {
            seen.push(e.state(kind).clone());
        }
    }
    seen
}

#[test]
fn a_depth_table_of_the_constants_walk_takes_its_constants() {
    for lanes in [1, 2] {
        let mut e = Engine::local_pool(lanes, Duration::from_millis(2));
        let c = r#"{"scheme": "dlg4", "params": {"w": "3/40"}, "k0": 16}"#;
        let d = r#"{"scheme": "dlg4", "params": {"w": "3/40"}, "k0": 16, "beta": "1", "eps": ["1e-3", "1e-9"]}"#;
        e.submit(constants(c));
        e.submit(EngineRequest::Depth(depth_request(d)));
        // It walks nothing of its own: it waits for the constants table's walk.
        assert!(e.job(JobKind::Depth(Mode::Sound)).unwrap().attached);
        let seen = run_watching(&mut e, JobKind::Depth(Mode::Sound));
        let direct = depth_request(d).run().unwrap();
        let got = e.state(JobKind::Depth(Mode::Sound)).done().unwrap();
        // The same JSON as one walk of its own.
        assert_eq!(got.json_text(), serde_json::to_string(&direct).unwrap());
        // Rows 1..12 were shown before the end, exactly the final table's first rows.
        let partial = seen
            .iter()
            .find_map(|s| s.shown().and_then(JobOutput::depth).cloned())
            .expect("rows before the end");
        assert_eq!(partial.rows[..], direct.rows[..partial.rows.len()]);
        assert!(partial.rows.len() < 16);
        // A changed ε builds the table from the finished walk again.
        let d2 = d.replace("1e-9", "1e-6");
        e.submit(EngineRequest::Depth(depth_request(&d2)));
        e.run_until_idle();
        assert_eq!(
            e.state(JobKind::Depth(Mode::Sound)).done().unwrap().depth(),
            Some(&depth_request(&d2).run().unwrap())
        );
    }
}

#[test]
fn a_walk_of_one_kind_serves_that_kinds_depth_table_only() {
    let scheme = r#""scheme": "dlg4", "params": {"w": "3/40"}, "k0": 14"#;
    let depth = |surface: bool| {
        depth_request(&format!(
            r#"{{{scheme}, "beta": "1", "eps": ["1e-3", "1e-9"], "surface": {surface}}}"#
        ))
    };
    for (which, surface, attached) in [
        ("curve", false, true),
        ("curve", true, false),
        ("surface", true, true),
        ("surface", false, false),
        ("both", true, true),
    ] {
        let mut e = Engine::local_pool(2, Duration::from_millis(2));
        e.submit(constants(&format!(r#"{{{scheme}, "which": "{which}"}}"#)));
        e.submit(EngineRequest::Depth(depth(surface)));
        let kind = JobKind::Depth(Mode::Sound);
        assert_eq!(e.job(kind).unwrap().attached, attached, "{which} {surface}");
        e.run_until_idle();
        let report = e
            .state(JobKind::Constants)
            .done()
            .unwrap()
            .constants()
            .unwrap();
        assert_eq!(report.curve.is_empty(), which == "surface", "{which}");
        assert_eq!(report.surface.is_empty(), which == "curve", "{which}");
        // Attached or walking on its own, the table is the one its own request computes.
        assert_eq!(
            e.state(kind).done().unwrap().depth(),
            Some(&depth(surface).run().unwrap()),
            "{which} {surface}"
        );
    }
}

#[test]
fn a_pool_gives_the_tables_of_one_walk() {
    let mut e = Engine::local_pool(2, Duration::from_millis(2));
    let c = r#"{"scheme": "weissman6", "params": {"w": "3/256"}, "k0": 16, "mode": "paper"}"#;
    let d = r#"{"scheme": "dlm3", "k0": 15, "beta": "1/2", "eps": ["1e-4"], "mode": "sound"}"#;
    e.submit(constants(c));
    e.submit(EngineRequest::Depth(depth_request(d)));
    // Both walks are split over the two lanes (the depth table's is not the constants').
    assert_eq!(e.job(JobKind::Constants).unwrap().lanes, [0, 1]);
    let depth = e.job(JobKind::Depth(Mode::Sound)).unwrap();
    assert!(!depth.attached);
    assert_eq!(depth.lanes, [0, 1]);
    let seen = run_watching(&mut e, JobKind::Constants);
    // The first part streamed rows 1..12 before the merge.
    assert!(seen.iter().any(|s| {
        s.shown()
            .and_then(JobOutput::constants)
            .is_some_and(|r| r.k0 == 12)
    }));
    let direct_c = serde_json::from_str::<subdepth_core::request::ConstantsRequest>(c)
        .unwrap()
        .run()
        .unwrap();
    assert_eq!(
        e.state(JobKind::Constants).done().unwrap().json_text(),
        serde_json::to_string(&direct_c).unwrap()
    );
    let direct_d = depth_request(d).run().unwrap();
    assert_eq!(
        e.state(JobKind::Depth(Mode::Sound))
            .done()
            .unwrap()
            .json_text(),
        serde_json::to_string(&direct_d).unwrap()
    );
}

#[test]
fn cancelling_the_constants_walk_stops_the_depth_table_waiting_for_it() {
    let mut e = Engine::local_pool(2, Duration::from_millis(1));
    let c = r#"{"scheme": "chaikin", "k0": 17}"#;
    let d = r#"{"scheme": "chaikin", "k0": 17, "beta": "1", "eps": ["1e-3"]}"#;
    e.submit(constants(c));
    e.submit(EngineRequest::Depth(depth_request(d)));
    e.cancel(JobKind::Constants);
    assert!(matches!(
        e.state(JobKind::Constants),
        JobState::Cancelled(_)
    ));
    assert!(matches!(
        e.state(JobKind::Depth(Mode::Sound)),
        JobState::Cancelled(_)
    ));
    assert!(!e.busy());
    // Started again, the depth table is the core's.
    e.restart(constants(c));
    e.restart(EngineRequest::Depth(depth_request(d)));
    e.run_until_idle();
    assert_eq!(
        e.state(JobKind::Depth(Mode::Sound)).done().unwrap().depth(),
        Some(&depth_request(d).run().unwrap())
    );
}

#[test]
fn the_views_refinement_in_a_worker_is_the_one_it_computes_itself() {
    // The subdivision view sends refinements too large for a frame to the engine: the result
    // (through the worker's JSON both ways) is what the view computes in the frame.
    let spec = SchemeSpec {
        scheme: Some("dlm3".into()),
        ..Default::default()
    };
    let points = vec![
        vec![0.0, 0.0],
        vec![1.0, 0.0],
        vec![1.3, 0.8],
        vec![0.5, 1.3],
    ];
    let req = crate::engine::RefineRequest {
        scheme: spec.clone(),
        points: points.clone(),
        closed: true,
        levels: 5,
    };
    let mut e = Engine::on_this_thread(Duration::from_millis(5));
    e.submit(EngineRequest::View(req));
    e.run_until_idle();
    let got = e
        .state(JobKind::View)
        .done()
        .unwrap()
        .view()
        .unwrap()
        .clone();
    let text = serde_json::to_string(&got).unwrap();
    let back: crate::adapter::RefineView = serde_json::from_str(&text).unwrap();
    let direct = crate::adapter::refine_curve(&spec, &points, true, 5).unwrap();
    assert_eq!(back, direct);
    assert_eq!(
        direct.levels.iter().map(Vec::len).collect::<Vec<_>>(),
        [4, 8, 16, 32, 64, 128]
    );
    // The size the view decides by: a closed polygon has n m^k points at level k.
    assert_eq!(
        crate::subdivision::refined_points(4, 2, 5),
        4 + 8 + 16 + 32 + 64 + 128
    );
    assert_eq!(crate::subdivision::refined_points(5, 4, 8), 436_905);
}

/// A worker as the engine sees it: not on this thread, and its updates are whatever the test
/// puts in `inbox`.
struct FakeWorker {
    inbox: std::rc::Rc<std::cell::RefCell<Vec<Update>>>,
}

impl crate::lanes::Lane for FakeWorker {
    fn send(&mut self, _: Command) {}
    fn take(&mut self, _: Duration) -> (Vec<Update>, Option<String>) {
        (std::mem::take(&mut *self.inbox.borrow_mut()), None)
    }
    fn busy_here(&self) -> bool {
        false
    }
}

/// The shortest delay of a frame asked of a fresh repaint context while `f` runs (`None`: no
/// frame asked for).
fn frame_asked(f: impl FnOnce() -> bool) -> (bool, Option<Duration>) {
    let ctx = egui::Context::default();
    let asked = std::sync::Arc::new(std::sync::Mutex::new(None::<Duration>));
    let a = asked.clone();
    ctx.set_request_repaint_callback(move |info| {
        let mut a = a.lock().unwrap();
        *a = Some(a.map_or(info.delay, |d: Duration| d.min(info.delay)));
    });
    set_repaint_context(&ctx);
    let returned = f();
    let d = *asked.lock().unwrap();
    (returned, d)
}

#[test]
fn first_rows_and_ends_ask_for_a_frame_at_once_and_a_quiet_tables_end_waits() {
    let mut e = Engine::local_pool(1, Duration::from_millis(1));
    let inbox = std::rc::Rc::new(std::cell::RefCell::new(Vec::new()));
    e.lanes[0] = Some(Box::new(FakeWorker {
        inbox: inbox.clone(),
    }));
    let req = constants(r#"{"scheme": "chaikin", "k0": 6}"#);
    let EngineRequest::Constants(r) = &req else {
        unreachable!()
    };
    let report = r.run().unwrap();
    let rows = subdepth_core::request::ConstantsRequest {
        k0: Some(3),
        ..r.clone()
    }
    .run()
    .unwrap();
    e.submit(req.clone());
    let id = e.job(JobKind::Constants).unwrap().id;
    let update = |state| Update {
        kind: JobKind::Constants,
        id,
        state,
    };

    // A percentage: the next frame within PROGRESS_REPAINT, and poll does not ask for one.
    inbox.borrow_mut().push(update(WireState::Running {
        fraction: 0.5,
        partial: None,
    }));
    assert_eq!(frame_asked(|| e.poll()), (false, Some(PROGRESS_REPAINT)));
    // A stale job's message (another id) changes nothing.
    inbox.borrow_mut().push(Update {
        id: id + 100,
        ..update(WireState::Cancelled)
    });
    assert_eq!(frame_asked(|| e.poll()), (false, Some(PROGRESS_REPAINT)));
    assert!(e.state(JobKind::Constants).is_running());
    // The first rows: in the next frame; later rows within ROWS_REPAINT, between frames
    // (pump) as in a frame (poll).
    let partial = || WireState::Running {
        fraction: 0.6,
        partial: Some(JobOutput::Constants(Box::new(rows.clone()))),
    };
    inbox.borrow_mut().push(update(partial()));
    assert_eq!(frame_asked(|| e.poll()), (false, Some(NEXT_FRAME)));
    inbox.borrow_mut().push(update(partial()));
    assert_eq!(frame_asked(|| e.pump()), (false, Some(ROWS_REPAINT)));
    inbox.borrow_mut().push(update(partial()));
    assert_eq!(frame_asked(|| e.poll()), (false, Some(ROWS_REPAINT)));
    // The end: at once, as one frame (a delay of NEXT_FRAME, not egui's two for ZERO).
    inbox.borrow_mut().push(update(WireState::Done {
        output: JobOutput::Constants(Box::new(report.clone())),
        text: None,
    }));
    assert_eq!(frame_asked(|| e.pump()), (false, Some(NEXT_FRAME)));
    assert_eq!(
        e.state(JobKind::Constants).done().unwrap().constants(),
        Some(&report)
    );

    // The same end for a quiet kind waits for the rows' repaint, and its rows for the
    // percentage's.
    e.set_quiet(JobKind::Constants, true);
    e.submit(constants(r#"{"scheme": "chaikin", "k0": 7}"#));
    let id = e.job(JobKind::Constants).unwrap().id;
    let update = |state| Update {
        kind: JobKind::Constants,
        id,
        state,
    };
    inbox.borrow_mut().push(update(partial()));
    assert_eq!(frame_asked(|| e.pump()), (false, Some(ROWS_REPAINT)));
    inbox.borrow_mut().push(update(partial()));
    assert_eq!(frame_asked(|| e.pump()), (false, Some(PROGRESS_REPAINT)));
    inbox.borrow_mut().push(update(WireState::Done {
        output: JobOutput::Constants(Box::new(report.clone())),
        text: None,
    }));
    assert_eq!(frame_asked(|| e.pump()), (false, Some(ROWS_REPAINT)));
    assert!(e.state(JobKind::Constants).done().is_some());
    // Nothing left to do: no frame.
    assert_eq!(frame_asked(|| e.poll()), (false, None));
}
