//! The paper's Tables 1-12 exactly as printed, read from the data files in `tables/` of this crate
//! (one source of truth for the tests and for `subdepth reproduce`), and the ternary paper's
//! tables (Khan, Mustafa, Shahzad, Baleanu, Al-Qurashi, *Mathematics* 2020, 8(5), 817) as far as
//! its available copy goes, from `tables/ternary/` ([`ternary_tables`]; which cells exist and
//! how their schemes were identified: `docs/ternary-findings.md`).

use serde::Deserialize;

/// What a table holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TableKind {
    /// Table 1: `D_{k0}` per scheme.
    CurveConstants,
    /// Table 7: `F_{k0} G_{k0}` per scheme.
    SurfaceConstants,
    /// Tables 2-6: curve depth, rows k0, columns ε (Theorem 3).
    CurveDepth,
    /// Tables 8-12: surface depth, rows k0, columns ε (Theorem 6).
    SurfaceDepth,
}

/// One row of a constants table (Table 1 or 7, or the ternary paper's Table 1).
#[derive(Clone, Debug, PartialEq, Eq, Deserialize)]
pub struct ConstantsRow {
    /// The preset the row is about (the ternary tables: a name for the row's scheme).
    pub scheme: String,
    /// The row label as printed.
    pub label: String,
    /// The printed values for k0 = 1..5, as text.
    pub values: Vec<String>,
    /// The ternary tables: whether a scheme matching every printed cell was found (the paper's
    /// masks are not in its available copy).
    #[serde(default)]
    pub identified: Option<bool>,
    /// The ternary tables: the identified scheme's rules, `"a0; a1; a2"`.
    #[serde(default)]
    pub rules: Option<String>,
    /// The ternary tables: how the row was identified.
    #[serde(default)]
    pub note: Option<String>,
}

/// One row of a published depth table (Tables 2-6, 8-12).
#[derive(Clone, Debug, PartialEq, Eq, Deserialize)]
pub struct PublishedDepthRow {
    /// The k0 of the row.
    pub k0: usize,
    /// The printed depths, one per ε column.
    pub depths: Vec<i64>,
}

/// A published table.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct PublishedTable {
    /// Which paper: absent for the seed paper, `"ternary"` for the ternary paper.
    #[serde(default)]
    pub paper: Option<String>,
    /// The arity of the table's schemes (absent: 2).
    #[serde(default)]
    pub arity: Option<usize>,
    /// `false` when the available copy holds only part of the table (the ternary Table 3).
    #[serde(default)]
    pub complete: Option<bool>,
    /// Its number in the paper (1-12).
    pub table: u32,
    /// What it holds.
    pub kind: TableKind,
    /// The caption as printed.
    pub caption: String,
    /// Column headers (constants tables).
    #[serde(default)]
    pub columns: Vec<String>,
    /// Rows of a constants table.
    #[serde(default, rename = "rows")]
    rows_raw: Vec<toml::Value>,
    /// The preset of a depth table.
    #[serde(default)]
    pub scheme: Option<String>,
    /// The ε columns of a depth table, as printed.
    #[serde(default)]
    pub eps: Vec<String>,
}

impl PublishedTable {
    /// The rows of a constants table (Table 1 or 7).
    pub fn constants_rows(&self) -> Vec<ConstantsRow> {
        self.rows_raw
            .iter()
            .filter_map(|v| v.clone().try_into().ok())
            .collect()
    }
    /// The rows of a depth table.
    pub fn depth_rows(&self) -> Vec<PublishedDepthRow> {
        self.rows_raw
            .iter()
            .filter_map(|v| v.clone().try_into().ok())
            .collect()
    }
    /// The number of published cells.
    pub fn cells(&self) -> usize {
        match self.kind {
            TableKind::CurveConstants | TableKind::SurfaceConstants => {
                self.constants_rows().iter().map(|r| r.values.len()).sum()
            }
            _ => self.depth_rows().iter().map(|r| r.depths.len()).sum(),
        }
    }
}

const SOURCES: [&str; 12] = [
    include_str!("../tables/table01.toml"),
    include_str!("../tables/table02.toml"),
    include_str!("../tables/table03.toml"),
    include_str!("../tables/table04.toml"),
    include_str!("../tables/table05.toml"),
    include_str!("../tables/table06.toml"),
    include_str!("../tables/table07.toml"),
    include_str!("../tables/table08.toml"),
    include_str!("../tables/table09.toml"),
    include_str!("../tables/table10.toml"),
    include_str!("../tables/table11.toml"),
    include_str!("../tables/table12.toml"),
];

/// Every published table, in order.
///
/// ```
/// let t = subdepth_core::published::tables();
/// assert_eq!(t.len(), 12);
/// assert_eq!(t[3].cells(), 30);
/// ```
pub fn tables() -> Vec<PublishedTable> {
    SOURCES
        .iter()
        .map(|s| toml::from_str(s).expect("the table data files parse"))
        .collect()
}

/// Table `n` (1-12).
pub fn table(n: u32) -> Option<PublishedTable> {
    tables().into_iter().find(|t| t.table == n)
}

const TERNARY_SOURCES: [&str; 3] = [
    include_str!("../tables/ternary/table01.toml"),
    include_str!("../tables/ternary/table02.toml"),
    include_str!("../tables/ternary/table03.toml"),
];

/// The ternary paper's tables that its available copy holds, in order: Table 1 (curve
/// constants, 20 cells), Table 2 (depth, 35 cells), Table 3 (depth, the 21 cells of its first
/// three rows; `complete = false`).
///
/// ```
/// let t = subdepth_core::published::ternary_tables();
/// assert_eq!(t.iter().map(|t| t.cells()).collect::<Vec<_>>(), [20, 35, 21]);
/// assert!(t.iter().all(|t| t.paper.as_deref() == Some("ternary") && t.arity == Some(3)));
/// ```
pub fn ternary_tables() -> Vec<PublishedTable> {
    TERNARY_SOURCES
        .iter()
        .map(|s| toml::from_str(s).expect("the ternary table data files parse"))
        .collect()
}
