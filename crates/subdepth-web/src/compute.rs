//! Runs the core's incremental walk in slices, so that no frame takes more than a few
//! milliseconds however large K is.

use subdepth_core::constants::ConstantsJob;
use subdepth_core::convolution::JobStatus;
use subdepth_core::request::{ConstantsReport, ConstantsRequest, SchemeInfo};
use web_time::{Duration, Instant};

/// Time spent computing per frame (the rest of a 16 ms frame is for drawing).
pub const FRAME_BUDGET: Duration = Duration::from_millis(6);

/// Keeps one `step` around half a millisecond, so that a frame's budget is never overshot by
/// much.
pub fn adapt_chunk(chunk: &mut u64, took: Duration) {
    if took < Duration::from_micros(250) {
        *chunk = (*chunk * 2).min(1 << 20);
    } else if took > Duration::from_millis(1) {
        *chunk = (*chunk / 2).max(16);
    }
}

/// A constants computation in progress or finished.
pub enum Computation {
    /// Walking: the job, what it is for, and the node budget of one `step`.
    Running {
        /// The core's job.
        job: Box<ConstantsJob>,
        /// The scheme, exactly.
        info: SchemeInfo,
        /// The largest k0.
        k0: usize,
        /// Fraction done (0..1).
        fraction: f64,
        /// Nodes per `step` call, adapted to the measured speed.
        chunk: u64,
    },
    /// Finished.
    Done(Box<ConstantsReport>),
    /// Refused by the core (message says what and where).
    Failed(String),
}

impl Computation {
    /// Validates `req` and prepares the walk (nothing is walked yet).
    pub fn start(req: &ConstantsRequest) -> Self {
        match req.start() {
            Ok((job, info, _mode, k0)) => Computation::Running {
                job: Box::new(job),
                info,
                k0,
                fraction: 0.0,
                chunk: 256,
            },
            Err(e) => Computation::Failed(e.to_string()),
        }
    }

    /// Advances for at most about `budget` of wall time. Returns true while still running.
    pub fn advance(&mut self, budget: Duration) -> bool {
        let Computation::Running {
            job,
            info,
            k0,
            fraction,
            chunk,
        } = self
        else {
            return false;
        };
        let t0 = Instant::now();
        loop {
            let t = Instant::now();
            match job.step(*chunk) {
                JobStatus::Done => {
                    let c = job.result().expect("done");
                    *self = Computation::Done(Box::new(ConstantsReport::new(info.clone(), *k0, c)));
                    return false;
                }
                JobStatus::Running { fraction: f } => *fraction = f,
            }
            adapt_chunk(chunk, t.elapsed());
            if t0.elapsed() >= budget {
                return true;
            }
        }
    }

    /// Fraction done, 1 when finished.
    pub fn fraction(&self) -> f64 {
        match self {
            Computation::Running { fraction, .. } => *fraction,
            _ => 1.0,
        }
    }

    /// The report, once done.
    pub fn report(&self) -> Option<&ConstantsReport> {
        match self {
            Computation::Done(r) => Some(r),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sliced_equals_direct() {
        let req: ConstantsRequest =
            serde_json::from_str(r#"{"scheme": "dlm3", "k0": 12, "mode": "paper"}"#).unwrap();
        let mut c = Computation::start(&req);
        let mut frames = 0;
        while c.advance(Duration::from_micros(200)) {
            frames += 1;
        }
        assert!(frames > 0);
        assert_eq!(c.report().unwrap(), &req.run().unwrap());
    }

    #[test]
    fn refusal_is_a_message() {
        let req: ConstantsRequest =
            serde_json::from_str(r#"{"scheme": "chaikin", "k0": 99}"#).unwrap();
        let c = Computation::start(&req);
        assert!(
            matches!(c, Computation::Failed(ref m) if m.contains("k0 must be between 1 and 22"))
        );
    }
}
