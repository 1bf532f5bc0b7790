//! Atomic output: every file is first written in full to a temporary file in the directory of its
//! target, and renamed over the target only when all outputs of the command are ready. A failed or
//! interrupted run leaves no half-written file (the temporary files are removed when dropped).

use crate::error::CliError;
use std::io::Write;
use std::path::{Path, PathBuf};
use tempfile::NamedTempFile;

/// Output files written to temporary files, waiting to be renamed into place.
#[derive(Default)]
pub struct Staged {
    files: Vec<(NamedTempFile, PathBuf)>,
}

impl Staged {
    /// Writes `bytes` to a temporary file next to `target` (`arg` names the option, for errors).
    pub fn stage(&mut self, arg: &str, target: &Path, bytes: &[u8]) -> Result<(), CliError> {
        let dir = parent_dir(target);
        let cannot = |e: std::io::Error| {
            CliError::arg(arg, format!("cannot write {}: {e}", target.display()))
        };
        let mut file = tempfile::Builder::new()
            .prefix(".qzs-cont-")
            .suffix(".tmp")
            .tempfile_in(dir)
            .map_err(cannot)?;
        file.write_all(bytes).map_err(cannot)?;
        set_permissions(file.as_file(), target).map_err(cannot)?;
        file.as_file().sync_all().map_err(cannot)?;
        self.files.push((file, target.to_path_buf()));
        Ok(())
    }

    /// Renames every staged file onto its target.
    pub fn commit(self) -> Result<(), CliError> {
        for (file, target) in self.files {
            file.persist(&target).map_err(|e| {
                CliError::failure(format!("cannot write {}: {}", target.display(), e.error))
            })?;
        }
        Ok(())
    }
}

/// Temporary files are private (0600); the output gets the target's permissions if it exists,
/// else the usual 0644 of a new file.
#[cfg(unix)]
fn set_permissions(file: &std::fs::File, target: &Path) -> std::io::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    let mode = std::fs::metadata(target)
        .map(|m| m.permissions().mode())
        .unwrap_or(0o644);
    file.set_permissions(std::fs::Permissions::from_mode(mode & 0o7777))
}

#[cfg(not(unix))]
fn set_permissions(_file: &std::fs::File, _target: &Path) -> std::io::Result<()> {
    Ok(())
}

/// The directory a file is written in (`.` for a bare file name).
pub fn parent_dir(target: &Path) -> &Path {
    match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Checks before any computation that `target` can be written: its directory exists and it is not
/// a directory itself.
pub fn check_writable(arg: &str, target: &Path) -> Result<(), CliError> {
    let dir = parent_dir(target);
    if !dir.is_dir() {
        return Err(CliError::arg(
            arg,
            format!("directory {} does not exist", dir.display()),
        ));
    }
    if target.is_dir() {
        return Err(CliError::arg(
            arg,
            format!("{} is a directory; give a file name", target.display()),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn staged_files_appear_only_on_commit() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("a.json");
        let mut staged = Staged::default();
        staged.stage("--out", &target, b"{}").unwrap();
        assert!(!target.exists());
        staged.commit().unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"{}");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn dropped_staging_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("a.json");
        {
            let mut staged = Staged::default();
            staged.stage("--out", &target, b"{}").unwrap();
        }
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
