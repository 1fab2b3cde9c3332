//! Where the [`crate::engine::Engine`]'s jobs run: a *lane* is one [`Scheduler`], either in a
//! dedicated Web Worker (the page; `WorkerLane`, wasm32 only) or on the calling thread
//! ([`LocalLane`]: natively, and in a browser that cannot start a worker). The engine talks to
//! both the same way: it sends [`Command`]s and takes [`Update`]s.

use web_time::Duration;

use crate::worker::{Command, Scheduler, Update};

/// One place computing jobs.
pub trait Lane {
    /// Sends a command (a submission or a cancel).
    fn send(&mut self, c: Command);
    /// The updates since the last call; a lane on this thread first computes for `budget`.
    /// The second value says why the lane stopped, if it did (its jobs are lost).
    fn take(&mut self, budget: Duration) -> (Vec<Update>, Option<String>);
    /// Whether this lane computes on the calling thread (then the engine must keep polling
    /// while it is busy).
    fn busy_here(&self) -> bool;
    /// Whether messages are waiting that the last [`Lane::take`] left for lack of time.
    fn pending(&self) -> bool {
        false
    }
}

/// A scheduler on the calling thread, `budget` per [`Lane::take`].
#[derive(Default)]
pub struct LocalLane {
    scheduler: Scheduler,
    outbox: Vec<Update>,
}

impl Lane for LocalLane {
    fn send(&mut self, c: Command) {
        let u = self.scheduler.command(c);
        self.outbox.extend(u);
    }

    fn take(&mut self, budget: Duration) -> (Vec<Update>, Option<String>) {
        let mut out = std::mem::take(&mut self.outbox);
        if self.scheduler.busy() {
            out.extend(self.scheduler.run(budget));
        }
        (out, None)
    }

    fn busy_here(&self) -> bool {
        self.scheduler.busy() || !self.outbox.is_empty()
    }
}

#[cfg(target_arch = "wasm32")]
pub use web::{WorkerLane, worker_count};

#[cfg(target_arch = "wasm32")]
mod web {
    use std::cell::RefCell;
    use std::rc::Rc;

    use wasm_bindgen::JsCast;
    use wasm_bindgen::prelude::*;
    use web_time::Duration;

    use super::Lane;
    use crate::worker::{Command, Update};

    #[derive(Default)]
    struct Inbox {
        messages: Vec<String>,
        dead: Option<String>,
    }

    /// One dedicated worker running `web/worker.js` with this wasm's module.
    pub struct WorkerLane {
        worker: web_sys::Worker,
        inbox: Rc<RefCell<Inbox>>,
        _on_message: Closure<dyn FnMut(web_sys::MessageEvent)>,
        _on_error: Closure<dyn FnMut(web_sys::ErrorEvent)>,
    }

    /// How many workers the pool starts: `window.subdepthWorkers` if the page sets it (from
    /// `?workers=N`), else `navigator.hardwareConcurrency`, between 1 and
    /// [`crate::pool::MAX_WORKERS`].
    pub fn worker_count() -> usize {
        let global = js_sys::global();
        let set = js_sys::Reflect::get(&global, &"subdepthWorkers".into())
            .ok()
            .and_then(|v| v.as_f64());
        let cores = js_sys::Reflect::get(&global, &"navigator".into())
            .and_then(|n| js_sys::Reflect::get(&n, &"hardwareConcurrency".into()))
            .ok()
            .and_then(|v| v.as_f64())
            .unwrap_or(2.0);
        let n = set.unwrap_or(cores);
        (n.max(1.0) as usize).min(crate::pool::MAX_WORKERS)
    }

    impl WorkerLane {
        /// Starts the worker and hands it the compiled module.
        pub fn spawn() -> Result<WorkerLane, JsValue> {
            let opts = web_sys::WorkerOptions::new();
            opts.set_type(web_sys::WorkerType::Module);
            let worker = web_sys::Worker::new_with_options("./worker.js", &opts)?;
            let inbox = Rc::new(RefCell::new(Inbox::default()));
            let i = inbox.clone();
            let on_message = Closure::<dyn FnMut(web_sys::MessageEvent)>::new(
                move |e: web_sys::MessageEvent| {
                    if let Some(s) = e.data().as_string() {
                        // Only schedules (a pump or a frame): the message is in the inbox first.
                        crate::engine::arrived(&s);
                        i.borrow_mut().messages.push(s);
                    } else if let Ok(err) = js_sys::Reflect::get(&e.data(), &"fatal".into())
                        && let Some(s) = err.as_string()
                    {
                        i.borrow_mut().dead = Some(s);
                        crate::engine::arrived("\"failed\"");
                    }
                },
            );
            let i = inbox.clone();
            let on_error =
                Closure::<dyn FnMut(web_sys::ErrorEvent)>::new(move |e: web_sys::ErrorEvent| {
                    e.prevent_default();
                    i.borrow_mut().dead = Some(e.message());
                    crate::engine::arrived("\"failed\"");
                });
            worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
            worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
            let init = js_sys::Object::new();
            js_sys::Reflect::set(&init, &"init".into(), &wasm_bindgen::module())?;
            worker.post_message(&init)?;
            Ok(WorkerLane {
                worker,
                inbox,
                _on_message: on_message,
                _on_error: on_error,
            })
        }
    }

    impl Lane for WorkerLane {
        /// Posts a command (as JSON text).
        fn send(&mut self, c: Command) {
            match serde_json::to_string(&c) {
                Ok(text) => {
                    if let Err(e) = self.worker.post_message(&JsValue::from_str(&text)) {
                        self.inbox.borrow_mut().dead = Some(format!("{e:?}"));
                    }
                }
                Err(e) => log::warn!("cannot serialise a command: {e}"),
            }
        }

        /// The messages received since the last call, parsed in order for about `budget`
        /// (parsing a message of rows costs milliseconds; those left are read at the next
        /// call, [`Lane::pending`]).
        fn take(&mut self, budget: Duration) -> (Vec<Update>, Option<String>) {
            let deadline = web_time::Instant::now() + budget;
            let mut i = self.inbox.borrow_mut();
            let mut out = Vec::new();
            let mut read = 0;
            while read < i.messages.len() && web_time::Instant::now() < deadline {
                match serde_json::from_str::<Vec<Update>>(&i.messages[read]) {
                    Ok(u) => out.extend(u),
                    Err(e) => log::warn!("bad message from a worker: {e}"),
                }
                read += 1;
            }
            i.messages.drain(..read);
            // A stopped worker's jobs fail only once its last messages are read.
            let dead = if i.messages.is_empty() {
                i.dead.take()
            } else {
                None
            };
            (out, dead)
        }

        fn pending(&self) -> bool {
            !self.inbox.borrow().messages.is_empty()
        }

        fn busy_here(&self) -> bool {
            false
        }
    }

    impl Drop for WorkerLane {
        fn drop(&mut self) {
            self.worker.terminate();
        }
    }
}

/// A [`LocalLane`] whose commands and updates go through their JSON text both ways, as a
/// worker's do ([`crate::engine::Engine::warm_up`] runs the page's decoding paths with it).
#[derive(Default)]
pub struct TextLane(LocalLane);

impl Lane for TextLane {
    fn send(&mut self, c: Command) {
        let text = serde_json::to_string(&c).unwrap_or_default();
        self.0.send(serde_json::from_str(&text).unwrap_or(c));
    }

    fn take(&mut self, budget: Duration) -> (Vec<Update>, Option<String>) {
        let (updates, dead) = self.0.take(budget);
        let text = serde_json::to_string(&updates).unwrap_or_default();
        match serde_json::from_str(&text) {
            Ok(u) => (u, dead),
            Err(e) => (Vec::new(), Some(format!("updates do not read back: {e}"))),
        }
    }

    fn busy_here(&self) -> bool {
        self.0.busy_here()
    }
}
