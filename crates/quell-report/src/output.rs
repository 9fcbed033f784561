//! The output folder, the only part of the crate that touches files: everything is written
//! into a temporary sibling folder `.<name>.tmp-<pid>` and renamed onto the final path by
//! `commit()`, so a half-written result is never presented as complete; and single files
//! written the same way (`write_file_atomically`).

use crate::error::ReportError;
use crate::figure::Figure;
use crate::html::Report;
use crate::names::check_file_name;
use crate::render::{render_png, render_svg};
use std::collections::HashSet;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, PoisonError};

/// Temporary folders held by live `OutputFolder`s of this process.
static ACTIVE: Mutex<Option<HashSet<PathBuf>>> = Mutex::new(None);

fn claim(path: &Path) -> bool {
    let mut guard = ACTIVE.lock().unwrap_or_else(PoisonError::into_inner);
    guard.get_or_insert_with(HashSet::new).insert(path.to_owned())
}

fn release(path: &Path) {
    let mut guard = ACTIVE.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some(set) = guard.as_mut() {
        set.remove(path);
    }
}

/// A result folder being written. Dropping it without `commit` removes the temporary folder.
#[derive(Debug)]
pub struct OutputFolder {
    final_dir: PathBuf,
    tmp_dir: PathBuf,
    committed: bool,
}

/// The two files written for one figure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FigureFiles {
    /// `NAME.svg` in the temporary folder.
    pub svg: PathBuf,
    /// `NAME.png` in the temporary folder.
    pub png: PathBuf,
}

impl OutputFolder {
    /// Starts writing a result that will appear at `final_dir` on `commit`. Creates the parent
    /// folder if needed and a fresh temporary sibling (a stale one from a dead process with
    /// the same id is removed).
    pub fn create(final_dir: impl AsRef<Path>) -> Result<Self, ReportError> {
        let final_dir = final_dir.as_ref().to_path_buf();
        let name = final_dir
            .file_name()
            .and_then(|n| n.to_str())
            .filter(|n| !n.is_empty() && *n != "." && *n != "..")
            .ok_or_else(|| ReportError::InvalidFileName {
                name: final_dir.display().to_string(),
            })?
            .to_owned();
        let parent = match final_dir.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if final_dir.exists() && !final_dir.is_dir() {
            return Err(ReportError::NotADirectory { path: final_dir });
        }
        fs::create_dir_all(&parent).map_err(|e| ReportError::io(&parent, e))?;
        let tmp_dir = parent.join(format!(".{name}.tmp-{}", std::process::id()));
        if !claim(&tmp_dir) {
            return Err(ReportError::FolderBusy { path: tmp_dir });
        }
        let folder = Self {
            final_dir,
            tmp_dir,
            committed: false,
        };
        if folder.tmp_dir.exists() {
            fs::remove_dir_all(&folder.tmp_dir).map_err(|e| ReportError::io(&folder.tmp_dir, e))?;
        }
        fs::create_dir(&folder.tmp_dir).map_err(|e| ReportError::io(&folder.tmp_dir, e))?;
        Ok(folder)
    }

    /// The temporary folder files are written into.
    pub fn path(&self) -> &Path {
        &self.tmp_dir
    }

    /// Where the folder appears on `commit`.
    pub fn final_path(&self) -> &Path {
        &self.final_dir
    }

    /// Renders `figure` and writes `name.svg` and `name.png`.
    pub fn write_figure(&self, name: &str, figure: &Figure) -> Result<FigureFiles, ReportError> {
        check_file_name(name)?;
        let svg = render_svg(figure)?;
        let png = render_png(figure)?;
        Ok(FigureFiles {
            svg: self.write_bytes(&format!("{name}.svg"), svg.as_bytes())?,
            png: self.write_bytes(&format!("{name}.png"), &png)?,
        })
    }

    /// Writes `name.json` (pretty-printed, with a final newline).
    pub fn write_json(&self, name: &str, value: &serde_json::Value) -> Result<PathBuf, ReportError> {
        check_file_name(name)?;
        let file = format!("{name}.json");
        let mut text = serde_json::to_string_pretty(value).map_err(|source| ReportError::Json {
            path: self.tmp_dir.join(&file),
            source,
        })?;
        text.push('\n');
        self.write_bytes(&file, text.as_bytes())
    }

    /// Writes `name.csv` with one column per header entry; all columns must have the same
    /// length. Values use the shortest text that reads back to the same `f64`.
    pub fn write_csv(&self, name: &str, header: &[&str], columns: &[&[f64]]) -> Result<PathBuf, ReportError> {
        check_file_name(name)?;
        let file = format!("{name}.csv");
        let shape = |reason: String| ReportError::CsvShape {
            name: file.clone(),
            reason,
        };
        if header.len() != columns.len() {
            return Err(shape(format!(
                "{} header entries for {} columns",
                header.len(),
                columns.len()
            )));
        }
        let rows = columns.first().map_or(0, |c| c.len());
        if let Some(i) = columns.iter().position(|c| c.len() != rows) {
            return Err(shape(format!(
                "column `{}` has {} values, the first has {rows}",
                header[i],
                columns[i].len()
            )));
        }
        let path = self.tmp_dir.join(&file);
        let csv_err = |source| ReportError::Csv {
            path: path.clone(),
            source,
        };
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(header).map_err(csv_err)?;
        for r in 0..rows {
            w.write_record(columns.iter().map(|c| csv_number(c[r])))
                .map_err(csv_err)?;
        }
        let bytes = w
            .into_inner()
            .map_err(|e| ReportError::io(&path, e.into_error()))?;
        self.write_bytes(&file, &bytes)
    }

    /// Renders `report` and writes `report.html`.
    pub fn write_html(&self, report: &Report) -> Result<PathBuf, ReportError> {
        let html = report.to_html()?;
        self.write_bytes("report.html", html.as_bytes())
    }

    /// Writes arbitrary bytes to `file_name` (a plain name with its extension).
    pub fn write_bytes(&self, file_name: &str, bytes: &[u8]) -> Result<PathBuf, ReportError> {
        check_file_name(file_name)?;
        let path = self.tmp_dir.join(file_name);
        fs::write(&path, bytes).map_err(|e| ReportError::io(&path, e))?;
        Ok(path)
    }

    /// Moves the finished folder onto the final path, replacing an older folder there, and
    /// returns the final path.
    pub fn commit(mut self) -> Result<PathBuf, ReportError> {
        let old = self.tmp_dir.with_file_name(format!(
            "{}.old",
            self.tmp_dir
                .file_name()
                .and_then(|n| n.to_str())
                .unwrap_or(".quell")
        ));
        let had_old = self.final_dir.exists();
        if had_old {
            if !self.final_dir.is_dir() {
                return Err(ReportError::NotADirectory {
                    path: self.final_dir.clone(),
                });
            }
            if old.exists() {
                fs::remove_dir_all(&old).map_err(|e| ReportError::io(&old, e))?;
            }
            fs::rename(&self.final_dir, &old).map_err(|e| ReportError::io(&self.final_dir, e))?;
        }
        if let Err(e) = fs::rename(&self.tmp_dir, &self.final_dir) {
            if had_old {
                // Put the previous result back; the new one stays in the temporary folder
                // until drop removes it.
                let _ = fs::rename(&old, &self.final_dir);
            }
            return Err(ReportError::io(&self.final_dir, e));
        }
        self.committed = true;
        release(&self.tmp_dir);
        if had_old {
            fs::remove_dir_all(&old).map_err(|e| ReportError::io(&old, e))?;
        }
        Ok(self.final_dir.clone())
    }
}

impl Drop for OutputFolder {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.tmp_dir);
            release(&self.tmp_dir);
        }
    }
}

/// Writes `bytes` to `path` through a temporary sibling `.<name>.tmp-<pid>` renamed onto it,
/// so that `path` never holds a partly written file (for a page beside result folders, such
/// as an index). The parent folder must exist; the file name must be a plain name.
pub fn write_file_atomically(path: impl AsRef<Path>, bytes: &[u8]) -> Result<(), ReportError> {
    let path = path.as_ref();
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| ReportError::InvalidFileName {
            name: path.display().to_string(),
        })?;
    check_file_name(name)?;
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    fs::write(&tmp, bytes).map_err(|e| ReportError::io(&tmp, e))?;
    fs::rename(&tmp, path).map_err(|e| {
        let _ = fs::remove_file(&tmp);
        ReportError::io(path, e)
    })
}

/// Shortest round-trip text of `v`; exponent form outside [1e-4, 1e15).
fn csv_number(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::csv_number;

    #[test]
    fn csv_numbers_round_trip() {
        for v in [0.1 + 0.2, 1e-300, -2.5e20, 12345.678, 0.0, 7.0] {
            let text = csv_number(v);
            assert_eq!(text.parse::<f64>().ok(), Some(v), "{text}");
        }
        assert_eq!(csv_number(1e-300), "1e-300");
        assert_eq!(csv_number(f64::NAN), "NaN");
    }
}
