//! Writing results: an output directory that is never silently reused, and files that
//! appear atomically (written to a temporary name, then renamed into place), so a crash
//! or Ctrl-C never leaves a half-written file under its final name.

pub mod csv;
pub mod vtk;

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Write `bytes` to `path` atomically (temporary file in the same directory + rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// Write to `path` atomically through a buffered writer.
pub fn write_atomic_with(path: &Path, f: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> io::Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let file = fs::File::create(&tmp)?;
        let mut w = io::BufWriter::new(file);
        f(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result.map_err(|e| io::Error::new(e.kind(), format!("{}: {e}", path.display())))
}

/// Prepare a fresh output directory: refuse an existing non-empty one unless `force`,
/// in which case its previous contents are removed first.
pub fn prepare_output_dir(dir: &Path, force: bool) -> Result<PathBuf, String> {
    if dir.exists() {
        if !dir.is_dir() {
            return Err(format!("{} exists and is not a directory", dir.display()));
        }
        let non_empty = fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?.next().is_some();
        if non_empty {
            if !force {
                return Err(format!(
                    "output directory {} already exists and is not empty; choose another with --out, or pass --force to replace it",
                    dir.display()
                ));
            }
            fs::remove_dir_all(dir).map_err(|e| format!("cannot clear {}: {e}", dir.display()))?;
        }
    }
    fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    Ok(dir.to_path_buf())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_leaves_no_temporary_file() {
        let d = std::env::temp_dir().join(format!("undex-atomic-{}", std::process::id()));
        fs::create_dir_all(&d).unwrap();
        let p = d.join("a.txt");
        write_atomic(&p, b"hello").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"hello");
        let names: Vec<_> = fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names.len(), 1, "{names:?}");
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn existing_output_directory_is_refused_without_force() {
        let d = std::env::temp_dir().join(format!("undex-outdir-{}", std::process::id()));
        fs::create_dir_all(&d).unwrap();
        fs::write(d.join("keep.txt"), b"x").unwrap();
        let e = prepare_output_dir(&d, false).unwrap_err();
        assert!(e.contains("--force"), "{e}");
        assert!(d.join("keep.txt").exists(), "nothing is removed without --force");
        prepare_output_dir(&d, true).unwrap();
        assert!(!d.join("keep.txt").exists());
        fs::remove_dir_all(&d).unwrap();
    }
}
