//! Polygon files: the control points `f^0_i` of eq. (1), one point per line.
//!
//! ```text
//! # a unit square (comments run from '#' to the end of the line)
//! 0, 0
//! 1 0        # commas, spaces or tabs separate coordinates
//! 1, 1
//! 0 1/1      # exact values: integers, decimals (read exactly), p/q, or 1e-3
//! ```
//!
//! Every point must have the same number of coordinates (at least one); blank and comment-only
//! lines are skipped. A coordinate contains no spaces or commas. Errors name the line and column
//! (both 1-based).

use num_rational::BigRational;

use crate::expr::{format_exact, parse_value};

/// Why a polygon file was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum PolygonFileError {
    /// A coordinate that does not parse.
    #[error("line {line}, column {column}: '{token}' is not a number ({reason})")]
    BadNumber {
        /// 1-based line.
        line: usize,
        /// 1-based column (characters) of the coordinate.
        column: usize,
        /// The coordinate text.
        token: String,
        /// Why.
        reason: String,
    },
    /// A point with a different number of coordinates than the first.
    #[error(
        "line {line}, column {column}: this point has {got} coordinates but the first point (line {first_line}) has {expected}"
    )]
    Dimension {
        /// 1-based line.
        line: usize,
        /// 1-based column of the first coordinate past the expected count (or of the line's end).
        column: usize,
        /// Its coordinates.
        got: usize,
        /// The first point's.
        expected: usize,
        /// Line of the first point.
        first_line: usize,
    },
    /// No points at all.
    #[error("the polygon file has no points (only blank or comment lines)")]
    Empty,
}

/// Reads exact points from polygon-file text (see the module docs).
///
/// ```
/// use subdepth_core::polygon_file::parse_polygon;
/// let pts = parse_polygon("# square\n0, 0\n1 0\n1,1 # top right\n0 1/2\n").unwrap();
/// assert_eq!(pts.len(), 4);
/// assert_eq!(pts[3][1].to_string(), "1/2");
/// let err = parse_polygon("0 0\n1 x\n").unwrap_err();
/// assert!(err.to_string().starts_with("line 2, column 3: 'x' is not a number"));
/// let err = parse_polygon("0 0\n1 2 3\n").unwrap_err();
/// assert!(err.to_string().starts_with("line 2, column 5: this point has 3 coordinates"));
/// ```
pub fn parse_polygon(text: &str) -> Result<Vec<Vec<BigRational>>, PolygonFileError> {
    let mut points: Vec<Vec<BigRational>> = Vec::new();
    let mut first_line = 0;
    for (li, raw) in text.lines().enumerate() {
        let line = li + 1;
        let content = raw.split('#').next().unwrap_or("");
        let mut coords = Vec::new();
        let mut columns = Vec::new();
        let mut start: Option<usize> = None;
        let chars: Vec<char> = content.chars().collect();
        for (ci, c) in chars.iter().chain(std::iter::once(&' ')).enumerate() {
            let sep = c.is_whitespace() || *c == ',';
            match (sep, start) {
                (false, None) => start = Some(ci),
                (true, Some(s)) => {
                    let token: String = chars[s..ci].iter().collect();
                    coords.push(parse_coordinate(&token).map_err(|reason| {
                        PolygonFileError::BadNumber {
                            line,
                            column: s + 1,
                            token: token.clone(),
                            reason,
                        }
                    })?);
                    columns.push(s + 1);
                    start = None;
                }
                _ => {}
            }
        }
        if coords.is_empty() {
            continue;
        }
        if let Some(first) = points.first() {
            if coords.len() != first.len() {
                let column = columns.get(first.len()).copied().unwrap_or(chars.len() + 1);
                return Err(PolygonFileError::Dimension {
                    line,
                    column,
                    got: coords.len(),
                    expected: first.len(),
                    first_line,
                });
            }
        } else {
            first_line = line;
        }
        points.push(coords);
    }
    if points.is_empty() {
        return Err(PolygonFileError::Empty);
    }
    Ok(points)
}

/// A number as an exact rational: an exact expression (`-3/4`, `0.154`, `1/2 + 1/3`) or a
/// decimal in scientific notation (`2.4e-11`, read exactly as `24/10^12`).
///
/// ```
/// use subdepth_core::polygon_file::parse_number;
/// assert_eq!(parse_number("2.4e-11").unwrap().to_string(), "3/125000000000");
/// assert_eq!(parse_number("-3/4").unwrap().to_string(), "-3/4");
/// assert_eq!(parse_number("1E3").unwrap().to_string(), "1000");
/// assert!(parse_number("1e").is_err());
/// ```
pub fn parse_number(token: &str) -> Result<BigRational, String> {
    match parse_value(token) {
        Ok(v) => Ok(v),
        Err(e) => {
            let t = token.trim();
            if let Some(pos) = t.find(['e', 'E']) {
                let (m, x) = (&t[..pos], &t[pos + 1..]);
                if let (Ok(m), Ok(x)) = (parse_value(m), x.parse::<i32>())
                    && x.unsigned_abs() <= 4000
                {
                    {
                        let p = BigRational::from_integer(num_traits::pow(
                            num_bigint::BigInt::from(10),
                            x.unsigned_abs() as usize,
                        ));
                        return Ok(if x >= 0 { m * p } else { m / p });
                    }
                }
            }
            Err(e.to_string())
        }
    }
}

fn parse_coordinate(token: &str) -> Result<BigRational, String> {
    parse_number(token)
}

/// Writes exact points as polygon-file text, after `#`-prefixed comment lines.
///
/// ```
/// use subdepth_core::polygon_file::{parse_polygon, write_polygon};
/// let pts = parse_polygon("0 1/2\n-1 3\n").unwrap();
/// let text = write_polygon(&pts, &["two points"]);
/// assert_eq!(text, "# two points\n0 1/2\n-1 3\n");
/// assert_eq!(parse_polygon(&text).unwrap(), pts);
/// ```
pub fn write_polygon(points: &[Vec<BigRational>], comments: &[&str]) -> String {
    let mut out = String::new();
    for c in comments {
        for l in c.lines() {
            out.push_str("# ");
            out.push_str(l);
            out.push('\n');
        }
    }
    for p in points {
        let line: Vec<String> = p.iter().map(format_exact).collect();
        out.push_str(&line.join(" "));
        out.push('\n');
    }
    out
}
