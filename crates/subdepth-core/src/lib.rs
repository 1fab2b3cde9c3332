//! Exact subdivision depth of binary subdivision schemes, and of schemes of any arity `m ≥ 2`.
//!
//! This crate implements, in exact rational arithmetic, the method of Shahzad, Khan, Ghaffar,
//! Mustafa, Nisar and Baleanu, *A Novel Numerical Algorithm to Estimate the Subdivision Depth of
//! Binary Subdivision Schemes* (Symmetry 2020, 12, 66): the convolution constants `D_{k0}`
//! (eqs. 8-15) and `F_{k0}`, `G_{k0}` (eqs. 16-22), in two modes:
//!
//! - [`Mode::Paper`] reproduces the published numbers exactly, conventions included;
//! - [`Mode::Sound`] (the default) gives the mathematically valid constants: the norms of the
//!   true difference operator, which the paper's Table 1 and Table 7 are not always.
//!
//! Every number is an [`Exact`] rational that carries its `f64` only for display.
//!
//! A scheme may have any arity `m ≥ 2`: `m` rules, `f^{k+1}_{m i + e} = Σ_j a_e[j] f^k_{i+j}`
//! ([`Scheme::parse_rules`], [`Scheme::from_rule_vecs`]); the constants walk residues mod `m^k`,
//! γ is Theorem 1's m-ary analogue ([`bounds`]) and the sound depth holds for every arity; the
//! ternary paper's tables (Khan et al., *Mathematics* 2020, 8(5), 817) are reproduced by
//! [`reproduce::reproduce_ternary`].
//!
//! # Examples
//!
//! The working set is at the root: `use subdepth_core::{…}` is all a caller needs (the
//! [`BigRational`] and [`BigInt`] inside every result are re-exported too).
//!
//! ```
//! use subdepth_core::{
//!     BigRational, DepthSettings, Mode, Pad, Scheme, TableCell, curve_constants, depth_table,
//! };
//!
//! // A preset, in both modes: the 3-point scheme (29) of the paper. The constants come as a
//! // slice indexed from 0: entry `k0 - 1` holds D_{k0}.
//! let dlm3 = Scheme::preset("dlm3")?;
//! let paper = curve_constants(&dlm3, Mode::Paper, 5)?;
//! let sound = curve_constants(&dlm3, Mode::Sound, 5)?;
//! assert_eq!(paper[3].d.to_string(), "1079/2048"); // Table 1's D_4 ≈ 0.52686 …
//! assert_eq!(sound[3].d.to_string(), "39/64");     // … but the true ‖S^4‖∞ is 0.609375.
//!
//! // A hand-typed mask with a parameter.
//! let s = Scheme::from_rules_with("0, 1, 0, 0", "-w, 1/2 + w, 1/2 + w, -w", &[("w", "1/16")],
//!                                 Pad::Refuse)?;
//! let d = curve_constants(&s, Mode::Sound, 2)?;
//! assert_eq!(d[0].d.to_string(), "5/8");
//!
//! // A depth table (Theorem 3, and its sound counterpart): rows k0 = 1..=5, read 1-based.
//! let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
//! let settings = DepthSettings::curve(5, q(1, 30), vec![q(1, 1000)]);
//! let table = depth_table(&dlm3, Mode::Sound, &settings)?;
//! assert_eq!(table.row(1).unwrap().cells[0], TableCell::NoDepth); // D_1 = 3/2: no depth …
//! assert!(table.steps(5, 0).is_some());                         // … D_3 < 1: a guaranteed one
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Modules
//!
//! - [`scheme`], [`presets`], [`expr`]: the mask and its rules (eq. 2), the paper's schemes, exact
//!   expressions; [`difference`]: the difference masks (eqs. 3, 4, 7).
//! - [`convolution`], [`constants`]: the residue-class walk and the constants `D_{k0}` (eqs.
//!   8-15), `F_{k0}`, `G_{k0}` (eqs. 16-22); [`job`]: the one way to run a long computation.
//! - [`bounds`]: γ (Theorem 1), η, τ, ξ and ψ (Theorem 4), and the sound surface factor.
//! - [`beta`]: the β of Theorem 1 and β1, β2, β3 of Theorem 4 measured from control points.
//! - [`polygon_file`]: the polygon file format (the one reader and writer).
//! - [`depth`]: Theorems 2/3 and 5/6 as printed (paper mode, k in blocks of k0 steps) and the
//!   sound bound and depth (refinement steps), with proofs in the module docs; the typed
//!   [`depth_table`].
//! - [`mod@refine`], [`measure`]: refinement of control polygons and grids in `R^N` and the measured
//!   error; [`worst_case`], [`mod@verify`]: the inputs that attain the constants, and every bound
//!   checked on them.
//! - [`request`]: the JSON requests and reports of the CLI and the web page
//!   ([`request::constants`], [`request::depth`], [`request::verify`]), a thin adapter over the
//!   typed functions.
//! - [`explain`]: the derivation of one `D_{k0}`, γ and depth, step by step (teaching).
//! - [`rate`]: the contraction rate ρ bracketed, `max ρ(T_w)^{1/|w|} ≤ ρ ≤ min_k D_k^{1/k}`.
//! - [`sweep`]: `D_{k0}`, its rate and the depth as functions of one or two parameters, sharded.
//! - [`published`], [`reproduce`]: the paper's Tables 1-12 (and the ternary paper's Tables 1-3)
//!   as data, recomputed, β (X = γβ) fitted per rounding rule.
//!
//! ```
//! use subdepth_core::request::DepthRequest;
//! let req: DepthRequest = serde_json::from_str(
//!     r#"{"scheme": "dlm3", "beta": "1/30", "eps": ["1e-3"]}"#).unwrap();
//! let rep = req.run().unwrap();
//! assert_eq!(rep.rows[0].depths[0].steps, None);      // D_1 = 3/2: no depth from k0 = 1
//! assert!(rep.rows[4].depths[0].steps.is_some());     // D_3 < 1: a guaranteed depth
//! ```
//!
//! # Feature flags
//!
//! - `serde` (default): `Serialize`/`Deserialize` for results; exact values serialise as
//!   `{"exact": "p/q", "value": 0.5}`.
//! - `published` (default): the paper's Tables 1-12 as data ([`published`]).

pub mod beta;
pub mod bounds;
pub mod constants;
pub mod convolution;
pub mod depth;
pub mod difference;
pub mod exact;
pub mod explain;
pub mod expr;
pub mod geometry;
pub mod job;
pub mod measure;
mod named;
pub mod polygon_file;
pub mod presets;
#[cfg(feature = "published")]
pub mod published;
pub mod rate;
pub mod refine;
#[cfg(feature = "published")]
pub mod reproduce;
pub mod request;
pub mod scheme;
pub mod sweep;
pub mod verify;
pub mod worst_case;

/// The depth request's old path (`subdepth_core::depth_request::DepthRequest`): now
/// [`request::depth`].
#[cfg(feature = "serde")]
pub use request::depth as depth_request;

// The working set, at the root (the modules stay public for the rest).
pub use constants::{
    Constants, ConstantsError, CurveConstant, Mode, SurfaceConstant, UnknownMode, curve_constants,
    surface_constants,
};
pub use depth::{
    Betas, DepthError, DepthSettings, DepthTable, Geometry, Rounding, TableCell, TableRow,
    UnknownRounding, depth_table, depth_table_from,
};
pub use exact::Exact;
pub use expr::ExprError;
pub use job::{Job, JobStatus};
/// The integers inside [`BigRational`] (re-exported with it).
pub use num_bigint::BigInt;
/// The exact rationals every result is made of (re-exported: no need to depend on
/// num-rational yourself, or to match its version).
pub use num_rational::BigRational;
pub use presets::{Preset, PresetError};
pub use refine::{Grid, Polygon, refine, refine_grid};
pub use request::RequestError;
pub use scheme::{Pad, Rule, Scheme, SchemeError};
pub use verify::{VerifyReport, verify};

/// The crate README's example, compiled and run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
