//! Measured data of a strip: the three kinds and their CSV files.
//!
//! ```text
//! impedance:  f_hz,z_abs_ohm,z_phase_deg      (a sweep; f > 0, |Z| > 0)
//! current:    t_s,v_volt,i_amp                (a trace; t ≥ 0 increasing)
//! tip:        t_s,v_volt,tip_m                (a trace; t ≥ 0 increasing)
//! ```
//!
//! Columns are found by name in the header line (any order, extra columns
//! ignored); blank lines and lines starting with `#` are skipped. Every
//! refusal is an [`Error::DataFile`] naming the file, the 1-based line and
//! column, and the rule broken.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// What a data file measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum DataKind {
    /// Impedance sweep: `f_hz,z_abs_ohm,z_phase_deg`.
    Impedance,
    /// Current trace: `t_s,v_volt,i_amp`.
    Current,
    /// Tip-displacement trace: `t_s,v_volt,tip_m`.
    Tip,
}

impl DataKind {
    /// Every kind.
    pub const ALL: [DataKind; 3] = [DataKind::Impedance, DataKind::Current, DataKind::Tip];

    /// Stable name (the scene's `kind`).
    pub fn name(self) -> &'static str {
        match self {
            DataKind::Impedance => "impedance",
            DataKind::Current => "current",
            DataKind::Tip => "tip",
        }
    }

    /// The three required column names, in contract order.
    pub fn columns(self) -> [&'static str; 3] {
        match self {
            DataKind::Impedance => ["f_hz", "z_abs_ohm", "z_phase_deg"],
            DataKind::Current => ["t_s", "v_volt", "i_amp"],
            DataKind::Tip => ["t_s", "v_volt", "tip_m"],
        }
    }
}

/// One data file, read and checked: three columns of equal length.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    /// What it measures.
    pub kind: DataKind,
    /// Where it came from (for messages).
    pub file: String,
    /// First column: f \[Hz\] or t \[s\].
    pub x: Vec<f64>,
    /// Second column: |Z| \[Ω\] or v \[V\].
    pub a: Vec<f64>,
    /// Third column: arg Z \[deg\], i \[A\] or tip \[m\].
    pub b: Vec<f64>,
    /// The 1-based line of each row (for messages).
    pub lines: Vec<usize>,
}

impl Dataset {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// No rows.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Residuals this dataset contributes to a fit (impedance: ln|Z| and
    /// the phase per row; traces: one per row).
    pub fn residual_count(&self) -> usize {
        match self.kind {
            DataKind::Impedance => 2 * self.len(),
            DataKind::Current | DataKind::Tip => self.len(),
        }
    }

    /// The file name without its directories (for titles).
    pub fn file_name(&self) -> &str {
        self.file.rsplit(['/', '\\']).next().unwrap_or(&self.file)
    }

    /// Reads `path` as `kind`.
    pub fn read(path: &Path, kind: DataKind) -> Result<Dataset> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| Error::DataFile {
            file: file.clone(),
            line: 0,
            column: 0,
            message: format!("cannot read: {e}"),
        })?;
        Dataset::parse(&text, &file, kind)
    }

    /// Parses CSV `text` (named `file` in messages) as `kind`.
    ///
    /// ```
    /// use ipmc3d::identify::{DataKind, Dataset};
    /// let d = Dataset::parse("f_hz,z_abs_ohm,z_phase_deg\n1,100,-45\n", "s.csv",
    ///     DataKind::Impedance).unwrap();
    /// assert_eq!(d.a, vec![100.0]);
    /// let e = Dataset::parse("f_hz,z_abs_ohm\n1,100\n", "s.csv", DataKind::Impedance)
    ///     .unwrap_err().to_string();
    /// assert!(e.contains("s.csv") && e.contains("line 1") && e.contains("z_phase_deg"));
    /// ```
    pub fn parse(text: &str, file: &str, kind: DataKind) -> Result<Dataset> {
        let err = |line: usize, column: usize, message: String| Error::DataFile {
            file: file.to_string(),
            line,
            column,
            message,
        };
        let mut rows = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let Some((hline, header)) = rows.next() else {
            return Err(err(
                1,
                1,
                format!(
                    "no header line: expected columns {}",
                    kind.columns().join(",")
                ),
            ));
        };
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let mut idx = [0usize; 3];
        for (slot, want) in idx.iter_mut().zip(kind.columns()) {
            *slot = names.iter().position(|n| *n == want).ok_or_else(|| {
                err(
                    hline,
                    names.len() + 1,
                    format!(
                        "missing column `{want}` for kind `{}`: the header has {:?}, needed {}",
                        kind.name(),
                        names,
                        kind.columns().join(",")
                    ),
                )
            })?;
        }
        let mut d = Dataset {
            kind,
            file: file.to_string(),
            x: vec![],
            a: vec![],
            b: vec![],
            lines: vec![],
        };
        for (line, row) in rows {
            let cells: Vec<&str> = row.split(',').map(str::trim).collect();
            let mut v = [0.0; 3];
            for (c, (&i, name)) in idx.iter().zip(kind.columns()).enumerate() {
                let cell = cells.get(i).ok_or_else(|| {
                    err(
                        line,
                        i + 1,
                        format!(
                            "missing value of `{name}`: {} cells, the header has {}",
                            cells.len(),
                            names.len()
                        ),
                    )
                })?;
                let x: f64 = cell.parse().map_err(|_| {
                    err(line, i + 1, format!("`{name}` = {cell:?} is not a number"))
                })?;
                if !x.is_finite() {
                    return Err(err(
                        line,
                        i + 1,
                        format!("`{name}` = {cell} is not finite: allowed a finite number"),
                    ));
                }
                v[c] = x;
            }
            let rule = match kind {
                DataKind::Impedance if v[0] <= 0.0 => {
                    Some((0, "f_hz > 0 (a negative or zero frequency)"))
                }
                DataKind::Impedance if v[1] <= 0.0 => Some((1, "z_abs_ohm > 0")),
                DataKind::Current | DataKind::Tip if v[0] < 0.0 => Some((0, "t_s ≥ 0")),
                DataKind::Current | DataKind::Tip if d.x.last().is_some_and(|&t| v[0] <= t) => {
                    Some((0, "t_s strictly increasing"))
                }
                _ => None,
            };
            if let Some((c, allowed)) = rule {
                return Err(err(
                    line,
                    idx[c] + 1,
                    format!(
                        "`{}` = {} is out of range: allowed {allowed}",
                        kind.columns()[c],
                        v[c]
                    ),
                ));
            }
            d.x.push(v[0]);
            d.a.push(v[1]);
            d.b.push(v[2]);
            d.lines.push(line);
        }
        if d.is_empty() {
            return Err(err(hline + 1, 1, "no data rows after the header".into()));
        }
        Ok(d)
    }

    /// Writes the dataset as CSV with the contract's header (`# comment`
    /// lines first). Values use Rust's shortest round-trip formatting.
    pub fn to_csv(&self, comments: &[String]) -> String {
        let mut out = String::new();
        for c in comments {
            out.push_str(&format!("# {c}\n"));
        }
        out.push_str(&self.kind.columns().join(","));
        out.push('\n');
        for i in 0..self.len() {
            out.push_str(&format!(
                "{:e},{:e},{:e}\n",
                self.x[i], self.a[i], self.b[i]
            ));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refusal(text: &str, kind: DataKind) -> (usize, usize, String) {
        match Dataset::parse(text, "x.csv", kind) {
            Err(Error::DataFile {
                line,
                column,
                message,
                ..
            }) => (line, column, message),
            other => panic!("expected a DataFile refusal, got {other:?}"),
        }
    }

    /// Every refusal names the line and column of the offending cell.
    #[test]
    fn dataset_refusals_name_line_and_column() {
        let h = "f_hz,z_abs_ohm,z_phase_deg\n";
        let (l, c, m) = refusal(&format!("{h}1,2,3\n-1,2,3\n"), DataKind::Impedance);
        assert_eq!((l, c), (3, 1), "{m}");
        assert!(m.contains("f_hz > 0"));
        let (l, c, _) = refusal(&format!("{h}1,NaN,3\n"), DataKind::Impedance);
        assert_eq!((l, c), (2, 2));
        let (l, c, _) = refusal(&format!("{h}1,2,abc\n"), DataKind::Impedance);
        assert_eq!((l, c), (2, 3));
        let (l, _, m) = refusal("t_s,v_volt\n0,1\n", DataKind::Tip);
        assert_eq!(l, 1);
        assert!(m.contains("tip_m"));
        let (l, c, _) = refusal("t_s,v_volt,i_amp\n0,1,2\n0,1,2\n", DataKind::Current);
        assert_eq!((l, c), (3, 1));
        let (l, c, _) = refusal(&format!("# c\n{h}1,2\n"), DataKind::Impedance);
        assert_eq!((l, c), (3, 3));
    }

    /// Columns are found by name, in any order, and the CSV writer round-trips.
    #[test]
    fn dataset_columns_by_name_and_round_trip() {
        let d = Dataset::parse(
            "z_phase_deg,extra,f_hz,z_abs_ohm\n-10,x,2.5,7\n",
            "y.csv",
            DataKind::Impedance,
        )
        .unwrap();
        assert_eq!((d.x[0], d.a[0], d.b[0]), (2.5, 7.0, -10.0));
        let back = Dataset::parse(&d.to_csv(&["made here".into()]), "y.csv", d.kind).unwrap();
        assert_eq!(back.x, d.x);
        assert_eq!(back.b, d.b);
    }
}
