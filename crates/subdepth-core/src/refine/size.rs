//! The caps of a refinement ([`super::MAX_POINTS`], [`super::MAX_TOTAL_POINTS`],
//! [`super::MAX_LEVELS`]) and the point counts of every level, checked before any work.

use super::{MAX_LEVELS, MAX_POINTS, MAX_TOTAL_POINTS, RefineError};

pub(super) fn check_points<T>(points: &[Vec<T>]) -> Result<usize, RefineError> {
    let first = points.first().ok_or(RefineError::Empty)?;
    let dim = first.len();
    if dim == 0 {
        return Err(RefineError::NoCoordinates);
    }
    for (index, p) in points.iter().enumerate() {
        if p.len() != dim {
            return Err(RefineError::Ragged {
                index,
                dim: p.len(),
                expected: dim,
            });
        }
    }
    Ok(dim)
}

/// The number of points of the next level of an m-ary scheme: `m n` closed, `m (n − t)` open
/// (`None` if too short; saturating, so that a count above the caps stays above them).
pub(super) fn next_count(n: usize, t: usize, closed: bool, m: usize) -> Option<usize> {
    if closed {
        Some(m.saturating_mul(n))
    } else if n > t {
        Some(m.saturating_mul(n - t))
    } else {
        None
    }
}

/// Point counts of levels `0..=levels` (one direction, arity `m`: the counts grow like `m^k`),
/// checked against the cap and the stencil.
pub(super) fn level_counts(
    n0: usize,
    other: usize,
    t: usize,
    closed: bool,
    m: usize,
    levels: usize,
) -> Result<Vec<usize>, RefineError> {
    if levels > MAX_LEVELS {
        return Err(RefineError::TooManyLevels {
            levels,
            cap: MAX_LEVELS,
        });
    }
    let mut counts = vec![n0];
    let mut n = n0;
    for level in 1..=levels {
        n = next_count(n, t, closed, m).ok_or(RefineError::TooShort {
            level: level - 1,
            points: n,
            needed: t + 1,
        })?;
        let total = n.saturating_mul(other);
        if total > MAX_POINTS {
            return Err(RefineError::TooManyPoints {
                level,
                points: total,
                cap: MAX_POINTS,
            });
        }
        counts.push(n);
    }
    Ok(counts)
}

/// Refuses a refinement whose levels together exceed [`MAX_TOTAL_POINTS`].
pub(super) fn check_total(
    levels: usize,
    counts: impl Iterator<Item = usize>,
) -> Result<(), RefineError> {
    let points = counts.fold(0usize, usize::saturating_add);
    if points > MAX_TOTAL_POINTS {
        return Err(RefineError::TooMuchOutput {
            levels,
            points,
            cap: MAX_TOTAL_POINTS,
        });
    }
    Ok(())
}
