//! One convergence table for every observed order of accuracy (after deal.II's
//! `ConvergenceTable`, `[dealii-step7]`).
//!
//! A row is one refinement level: its key (a spacing h, or a count n of cells,
//! steps or harmonics) and one error per column. The observed order between
//! rows i and j follows the table's [`RateFormula`]:
//!
//! ```text
//! Log2          p = log2(e_i / e_j) / (j − i)          (each level refines by 2)
//! SpacingRatio  p = ln(e_i / e_j) / ln(h_i / h_j)      (key = spacing, decreasing)
//! CountRatio    p = ln(e_i / e_j) / ln(n_j / n_i)      (key = count, increasing)
//! ```
//!
//! # References
//! - `[dealii-step7]` deal.II tutorial step-7, `ConvergenceTable::evaluate_convergence_rates`.

use std::fmt;

use crate::error::{Error, Result};

/// How an observed order is computed from two rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RateFormula {
    /// p = log2(e_i/e_j)/(j − i): every level refines the previous one by 2.
    Log2,
    /// p = ln(e_i/e_j)/ln(h_i/h_j), the key being a spacing h.
    SpacingRatio,
    /// p = ln(e_i/e_j)/ln(n_j/n_i), the key being a count n (cells, steps, harmonics).
    CountRatio,
}

/// Rows of (key, errors) with the observed orders between successive rows.
///
/// ```
/// use ipmc3d::convergence::{ConvergenceTable, RateFormula};
/// let mut t = ConvergenceTable::new("h", &["max"], RateFormula::SpacingRatio);
/// for h in [0.4, 0.2, 0.1] {
///     t.add_row(h, &[3.0 * h * h]).unwrap();
/// }
/// assert!((t.last_order(0).unwrap() - 2.0).abs() < 1e-12);
/// assert!(t.is_monotone_decreasing(0));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergenceTable {
    key_name: String,
    columns: Vec<String>,
    formula: RateFormula,
    keys: Vec<f64>,
    errors: Vec<Vec<f64>>,
}

impl ConvergenceTable {
    /// An empty table with key column `key_name` and error columns `columns`.
    pub fn new(key_name: &str, columns: &[&str], formula: RateFormula) -> Self {
        ConvergenceTable {
            key_name: key_name.to_string(),
            columns: columns.iter().map(|c| c.to_string()).collect(),
            formula,
            keys: Vec::new(),
            errors: Vec::new(),
        }
    }

    /// A one-column table built from matching slices of keys and errors.
    pub fn from_column(
        key_name: &str,
        column: &str,
        formula: RateFormula,
        keys: &[f64],
        errors: &[f64],
    ) -> Result<Self> {
        if keys.len() != errors.len() {
            return Err(Error::invalid(
                "convergence.errors length",
                errors.len(),
                &format!("{} (one per key)", keys.len()),
            ));
        }
        let mut t = ConvergenceTable::new(key_name, &[column], formula);
        for (&k, &e) in keys.iter().zip(errors) {
            t.add_row(k, &[e])?;
        }
        Ok(t)
    }

    /// Appends a level: its key and one error per column.
    pub fn add_row(&mut self, key: f64, errors: &[f64]) -> Result<()> {
        if errors.len() != self.columns.len() {
            return Err(Error::invalid(
                "convergence.row length",
                errors.len(),
                &format!("{} (one error per column)", self.columns.len()),
            ));
        }
        self.keys.push(key);
        self.errors.push(errors.to_vec());
        Ok(())
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.keys.len()
    }

    /// Whether the table has no rows.
    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }

    /// The errors of column `col`, one per row.
    ///
    /// # Panics
    /// If `col` is not a column index (a caller's contract).
    pub fn column(&self, col: usize) -> Vec<f64> {
        assert!(
            col < self.columns.len(),
            "column {col} of {}",
            self.columns.len()
        );
        self.errors.iter().map(|r| r[col]).collect()
    }

    /// The observed order between rows `i` and `j` (i < j) of column `col`.
    pub fn order_between(&self, col: usize, i: usize, j: usize) -> f64 {
        let (ei, ej) = (self.errors[i][col], self.errors[j][col]);
        match self.formula {
            RateFormula::Log2 => {
                let p = (ei / ej).log2();
                if j - i == 1 {
                    p
                } else {
                    p / (j - i) as f64
                }
            }
            RateFormula::SpacingRatio => (ei / ej).ln() / (self.keys[i] / self.keys[j]).ln(),
            RateFormula::CountRatio => (ei / ej).ln() / (self.keys[j] / self.keys[i]).ln(),
        }
    }

    /// Observed orders between successive rows of column `col` (len − 1 values).
    pub fn orders(&self, col: usize) -> Vec<f64> {
        (1..self.len())
            .map(|j| self.order_between(col, j - 1, j))
            .collect()
    }

    /// The observed order from the last pair of rows of column `col`; `None`
    /// with fewer than two rows.
    pub fn last_order(&self, col: usize) -> Option<f64> {
        let n = self.len();
        (n >= 2).then(|| self.order_between(col, n - 2, n - 1))
    }

    /// Whether the errors of column `col` decrease strictly from row to row.
    pub fn is_monotone_decreasing(&self, col: usize) -> bool {
        self.column(col).windows(2).all(|w| w[1] < w[0])
    }
}

impl fmt::Display for ConvergenceTable {
    /// One line per row: key, then each error followed by its order against
    /// the previous row (`-` in the first row).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:>12}", self.key_name)?;
        for c in &self.columns {
            write!(f, " {c:>12} {:>6}", "order")?;
        }
        writeln!(f)?;
        for (r, key) in self.keys.iter().enumerate() {
            write!(f, "{key:>12.4e}")?;
            for c in 0..self.columns.len() {
                write!(f, " {:>12.4e}", self.errors[r][c])?;
                if r == 0 {
                    write!(f, " {:>6}", "-")?;
                } else {
                    write!(f, " {:>6.3}", self.order_between(c, r - 1, r))?;
                }
            }
            writeln!(f)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn table_orders_exact_power_laws_every_formula() {
        // e = n^-3 on n = 10, 20, 40: every formula reads 3 to rounding.
        let n = [10.0, 20.0, 40.0];
        let e: Vec<f64> = n.iter().map(|v: &f64| v.powi(-3)).collect();
        let h: Vec<f64> = n.iter().map(|v| 1.0 / v).collect();
        for (f, keys) in [
            (RateFormula::Log2, &n[..]),
            (RateFormula::CountRatio, &n[..]),
            (RateFormula::SpacingRatio, &h[..]),
        ] {
            let t = ConvergenceTable::from_column("k", "e", f, keys, &e).unwrap();
            for p in t.orders(0) {
                assert!((p - 3.0).abs() < 1e-12, "{f:?}: {p}");
            }
            assert_abs_diff_eq!(t.order_between(0, 0, 2), 3.0, epsilon = 1e-12);
            assert!(t.is_monotone_decreasing(0));
        }
    }

    #[test]
    fn table_last_order_none_with_one_row() {
        let mut t = ConvergenceTable::new("h", &["a", "b"], RateFormula::Log2);
        t.add_row(1.0, &[1.0, 2.0]).unwrap();
        assert_eq!(t.last_order(1), None);
        assert!(t.add_row(0.5, &[1.0]).is_err());
        t.add_row(0.5, &[0.25, 2.0]).unwrap();
        assert_eq!(t.last_order(0), Some(2.0));
        assert!(!t.is_monotone_decreasing(1));
        let s = t.to_string();
        assert!(s.contains("order") && s.lines().count() == 3, "{s}");
    }
}
