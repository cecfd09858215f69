//! Writing result files whole: to a temporary name in the same folder, then
//! renamed, so an interrupted run never leaves a half-written file.

use crate::error::{Error, Result};
use std::io::Write;
use std::path::Path;

/// Write `contents` to `path` atomically (temp file + rename).
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let file_name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{file_name}.{}.tmp", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(contents)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}

/// An admissible value printed with `digits` decimals rounded down, so a
/// printed tolerance does not exceed the one computed (by more than the
/// relative 1e-12 that keeps 3.3 from printing as 3.29).
pub fn floor_text(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let f = 10f64.powi(digits as i32);
    format!("{:.digits$}", (v * f * (1.0 + 1e-12)).floor() / f)
}

/// A number for people: at most 9 significant digits, trailing zeros
/// dropped (350.00000000000006 → "350", 0.0394 → "0.0394").
pub fn num(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let digits = (9 - 1 - v.abs().log10().floor() as i32).clamp(0, 15) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// SHA-256 of bytes, as lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// Values for people, comma-separated, with one unit at the end:
/// "0, 2500, 5000 kg" (no brackets, no float noise).
pub fn list(values: &[f64], unit: &str) -> String {
    let items: Vec<String> = values.iter().map(|&v| num(v)).collect();
    if unit.is_empty() {
        items.join(", ")
    } else {
        format!("{} {unit}", items.join(", "))
    }
}

/// A CSV table held in memory: a header with units and rows of numbers.
pub struct Csv {
    text: String,
}

impl Csv {
    /// Start a table with the given column names.
    pub fn new(columns: &[&str]) -> Self {
        Csv {
            text: columns.join(",") + "\n",
        }
    }

    /// Append one row of already formatted cells.
    pub fn row(&mut self, cells: &[String]) {
        self.text.push_str(&cells.join(","));
        self.text.push('\n');
    }

    /// Write the table atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        write_atomic(path, self.text.as_bytes())
    }

    /// The table as text.
    pub fn as_str(&self) -> &str {
        &self.text
    }
}

/// A length [m] in mm, rounded to 1e-9 mm so that a value written in mm in
/// a study (0.175 m) comes back exactly (175, not 175.00000000000003).
pub fn mm_of(metres: f64) -> f64 {
    (metres * 1e12).round() / 1e9
}

/// A unit after a value: " kg/m", or nothing for a dimensionless one.
pub fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// A count with its noun, singular for one: "1 load", "601 loads".
pub fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn admissible_values_round_down() {
        assert_eq!(floor_text(3.3, 2), "3.30");
        assert_eq!(floor_text(4.369, 2), "4.36");
        assert_eq!(floor_text(0.5179, 3), "0.517");
        assert_eq!(floor_text(10.0, 3), "10.000");
        assert_eq!(floor_text(5.51999, 3), "5.519");
    }

    #[test]
    fn millimetres_come_back_as_written() {
        assert_eq!(mm_of(0.175), 175.0);
        assert_eq!(mm_of(0.05), 50.0);
    }

    #[test]
    fn numbers_for_people() {
        assert_eq!(num(350.00000000000006), "350");
        assert_eq!(num(175.00000000000003), "175");
        assert_eq!(num(0.0394), "0.0394");
        assert_eq!(num(1.1e8), "110000000");
        assert_eq!(num(-2.5), "-2.5");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(-0.0), "0");
        assert_eq!(list(&[0.0, 2500.0, 5000.0], "kg"), "0, 2500, 5000 kg");
    }

    #[test]
    fn atomic_write_replaces_whole_file_and_leaves_no_temp() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.csv");
        write_atomic(&p, b"first").unwrap();
        write_atomic(&p, b"second").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "second");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }
}
