//! The Sweep tab's computation (issue 14): `D_k0`, the rate `D_k0^{1/k0}`, the depth and the
//! rate bracket at every sample of a parameter range, by the core's [`SweepHeader::sample`],
//! one sample per [`Job::step`], in the page's worker ([`crate::worker`]). The samples stream to
//! the chart as they arrive ([`SweepJob::partial`]).
//!
//! ```
//! use subdepth_web::sweep_job::{SweepJob, SweepRequest};
//! use subdepth_core::Job;
//! let req: SweepRequest = serde_json::from_str(
//!     r#"{"scheme": "dlg4", "params": {"w": "0:1/8:1/16"}, "k0": 4, "eps": "1e-6"}"#,
//! ).unwrap();
//! let out = SweepJob::new(&req).unwrap().finish();
//! assert_eq!(out.samples.len(), 3);        // w = 0, 1/16, 1/8
//! assert_eq!(out.minimisers, [0]);          // w = 0: D_4 = 1/16, the least
//! // The paper's w = 3/40 (Tables 7, 11) lies in the range; 77/500 does not and is left out.
//! assert!(out.published.iter().any(|p| p.value.to_string() == "3/40"));
//! assert!(out.published.iter().all(|p| p.value.to_string() != "77/500"));
//! ```

use serde::{Deserialize, Serialize};
use subdepth_core::Mode;
use subdepth_core::expr::parse_value;
use subdepth_core::request::SchemeSpec;
use subdepth_core::sweep::{Published, SweepHeader, SweepSample, minimisers};
use subdepth_core::{Job, JobStatus};
use web_time::{Duration, Instant};

use crate::requests::JobOutput;

/// The most residue-class nodes one page sweep visits, `samples · (2^{k0+1} − 2)`: about ten
/// seconds in a worker (the core's own cap, [`SweepHeader::check_work`], is for a whole
/// machine; `subdepth sweep` on the command line takes more).
pub const PAGE_MAX_SWEEP_NODES: u64 = 1 << 22;

/// The least time between two streamed partial results (each carries every sample so far).
pub const STREAM_EVERY: Duration = Duration::from_millis(150);

/// A sweep as the page asks for it (the worker's `{"sweep": {…}}` request): the scheme with one
/// parameter given as a range `FROM:TO:STEP` (the others fixed), as `subdepth sweep --param`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SweepRequest {
    /// The scheme; the swept parameter's value is `FROM:TO:STEP`.
    #[serde(flatten)]
    pub scheme: SchemeSpec,
    /// k0 of every sample (default 8).
    pub k0: Option<usize>,
    /// Mode (default sound).
    pub mode: Option<Mode>,
    /// β (default `1/10`).
    pub beta: Option<String>,
    /// ε (default `1e-6`).
    pub eps: Option<String>,
    /// Whether each sample carries the rate bracket (default true).
    pub bracket: Option<bool>,
}

/// What a sweep computed: its header (the exact axes, k0, mode, β, ε), the samples so far in
/// index order, the published parameter values in the range and the least-rate samples.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepOutput {
    /// The sweep.
    pub header: SweepHeader,
    /// The samples computed, by index.
    pub samples: Vec<SweepSample>,
    /// The paper's parameter values for the swept parameter inside the range (e.g. dlg4's
    /// `w = 3/40`).
    pub published: Vec<Published>,
    /// Indices into `samples` of least `D_k0` (least rate), compared exactly.
    pub minimisers: Vec<usize>,
    /// Why a sample failed, if one did (the sweep stops there).
    pub error: Option<String>,
}

/// The sweep as a core [`Job`]: one sample per step.
pub struct SweepJob {
    header: SweepHeader,
    samples: Vec<SweepSample>,
    error: Option<String>,
    last_stream: Option<Instant>,
    streamed: usize,
}

impl SweepJob {
    /// Checks the request (the range, k0, β, ε, the scheme at the first sample, and the work:
    /// the core's cap and [`PAGE_MAX_SWEEP_NODES`]).
    pub fn new(req: &SweepRequest) -> Result<SweepJob, String> {
        let k0 = req.k0.unwrap_or(8);
        let header = SweepHeader::new(
            &req.scheme,
            k0,
            req.mode.unwrap_or_default(),
            req.beta.as_deref().unwrap_or("1/10"),
            req.eps.as_deref().unwrap_or("1e-6"),
            req.bracket.unwrap_or(true),
        )
        .map_err(|e| e.to_string())?;
        if header.axes.len() != 1 {
            return Err("the page sweeps one parameter; for a grid use `subdepth sweep`".into());
        }
        header.check_work(header.total).map_err(|e| e.to_string())?;
        let per = (1u64 << (k0 + 1)) - 2;
        let work = (header.total as u64).saturating_mul(per);
        if work > PAGE_MAX_SWEEP_NODES {
            return Err(format!(
                "{} samples at k0 = {k0} visit {} × (2^{} − 2) = {work} residue classes; the page sweeps at most {PAGE_MAX_SWEEP_NODES} (about ten seconds): take a coarser step, a shorter range or a smaller k0, or run `subdepth sweep` on the command line",
                header.total,
                header.total,
                k0 + 1
            ));
        }
        Ok(SweepJob {
            header,
            samples: Vec::new(),
            error: None,
            last_stream: None,
            streamed: 0,
        })
    }

    /// The samples so far, with the published values and the minimisers among them.
    pub fn output(&self) -> SweepOutput {
        SweepOutput {
            header: self.header.clone(),
            samples: self.samples.clone(),
            published: self.published(),
            minimisers: minimisers(&self.samples),
            error: self.error.clone(),
        }
    }

    /// The samples so far when new ones arrived and [`STREAM_EVERY`] has passed since the last
    /// partial result (the worker posts it; the chart draws it).
    pub fn partial(&mut self) -> Option<SweepOutput> {
        let due = self.last_stream.is_none_or(|t| t.elapsed() >= STREAM_EVERY);
        if !due || self.samples.len() == self.streamed {
            return None;
        }
        self.last_stream = Some(Instant::now());
        self.streamed = self.samples.len();
        Some(self.output())
    }

    /// The published values of the swept parameter within `FROM..=TO`.
    fn published(&self) -> Vec<Published> {
        let axis = &self.header.axes[0];
        let (Ok(from), Ok(to)) = (parse_value(&axis.from), parse_value(&axis.to)) else {
            return Vec::new();
        };
        let mut p = self.header.published();
        p.retain(|x| x.value.0 >= from && x.value.0 <= to);
        p
    }

    fn finished(&self) -> bool {
        self.error.is_some() || self.samples.len() >= self.header.total
    }
}

impl SweepJob {
    /// This job as the worker's [`Task`](crate::slicing::Task): sliced like every core job, and
    /// posting the samples so far (at most every [`STREAM_EVERY`]) while it runs.
    pub fn task(self) -> Box<dyn crate::slicing::Task> {
        Box::new(SweepTask(self))
    }
}

/// A [`SweepJob`] in the worker's scheduler (see [`SweepJob::task`]).
struct SweepTask(SweepJob);

impl crate::slicing::Task for SweepTask {
    fn advance(&mut self, chunk: &mut u64, deadline: Instant) -> crate::slicing::Step {
        use crate::slicing::{Step, run_slice};
        match run_slice(&mut self.0, chunk, deadline) {
            JobStatus::Running { fraction } => Step::Running {
                fraction,
                partial: self.0.partial().map(|o| JobOutput::Sweep(Box::new(o))),
            },
            JobStatus::Done => Step::Done(Ok(JobOutput::Sweep(Box::new(self.0.output())))),
        }
    }
}

impl Job for SweepJob {
    type Output = SweepOutput;

    /// Computes the next sample (whatever the budget: one sample at k0 ≤ 20 within the page's
    /// cap is at most a few milliseconds).
    fn step(&mut self, _budget: u64) -> JobStatus {
        if !self.finished() {
            match self.header.sample(self.samples.len()) {
                Ok(s) => self.samples.push(s),
                Err(e) => self.error = Some(e.to_string()),
            }
        }
        if self.finished() {
            JobStatus::Done
        } else {
            JobStatus::Running {
                fraction: self.progress(),
            }
        }
    }

    fn progress(&self) -> f64 {
        if self.finished() {
            1.0
        } else {
            self.samples.len() as f64 / self.header.total.max(1) as f64
        }
    }

    fn finish(mut self) -> SweepOutput {
        while self.step(0) != JobStatus::Done {}
        self.output()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use subdepth_core::request::{ConstantsRequest, ParamValue};

    fn req(range: &str, k0: usize) -> SweepRequest {
        let mut scheme = SchemeSpec {
            scheme: Some("dlg4".into()),
            ..Default::default()
        };
        scheme
            .params
            .insert("w".into(), ParamValue::Text(range.into()));
        SweepRequest {
            scheme,
            k0: Some(k0),
            mode: Some(Mode::Paper),
            ..Default::default()
        }
    }

    /// Every sample equals the constants table computed for its parameter on its own, and the
    /// minimiser is a sample of least D.
    #[test]
    fn samples_equal_the_constants_of_their_parameter() {
        let out = SweepJob::new(&req("0:1/8:1/40", 5)).unwrap().finish();
        assert_eq!(out.samples.len(), 6);
        for s in &out.samples {
            let mut scheme = SchemeSpec {
                scheme: Some("dlg4".into()),
                ..Default::default()
            };
            let w = s.params["w"].to_string();
            scheme
                .params
                .insert("w".into(), ParamValue::Text(w.clone()));
            let c = ConstantsRequest {
                scheme,
                k0: Some(5),
                mode: Some(Mode::Paper),
                which: None,
            }
            .run()
            .unwrap();
            assert_eq!(s.d, c.curve[4].d, "w = {w}");
        }
        let least = out.samples.iter().map(|s| &s.d).min().unwrap();
        assert!(!out.minimisers.is_empty());
        assert!(out.minimisers.iter().all(|&i| &out.samples[i].d == least));
        assert!(out.published.iter().any(|p| p.value.to_string() == "3/40"));
    }

    #[test]
    fn streams_and_refuses_too_much_work() {
        let mut j = SweepJob::new(&req("0:1/8:1/80", 4)).unwrap();
        assert!(j.partial().is_none()); // nothing computed yet
        assert!(matches!(j.step(1), JobStatus::Running { .. }));
        assert_eq!(j.partial().unwrap().samples.len(), 1);
        assert!(j.partial().is_none()); // nothing new
        let e = SweepJob::new(&req("0:1/8:1/8000", 12)).err().unwrap();
        assert!(e.contains("1001 samples at k0 = 12"), "{e}");
        assert!(e.contains("the page sweeps at most"), "{e}");
        let e = SweepJob::new(&req("1/8", 4)).err().unwrap();
        assert!(e.contains("nothing to sweep"), "{e}");
    }
}
