//! A crate that uses `subdepth-core` the way a downstream user does: through the root of its
//! API only, with no dependency on num-rational or num-bigint of its own. Its doctests are the
//! library examples of the crate README and of the project README, so those compile and run
//! against the public API exactly as written.

/// The crate README's example (`crates/subdepth-core/README.md`).
#[doc = include_str!("../../../crates/subdepth-core/README.md")]
#[cfg(doctest)]
pub struct CrateReadme;

/// The project README's library example.
#[doc = include_str!("../../../README.md")]
#[cfg(doctest)]
pub struct ProjectReadme;
