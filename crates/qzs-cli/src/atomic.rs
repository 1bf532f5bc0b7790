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
            CliError::failure(format!("{arg}: cannot write {}: {e}", target.display()))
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

/// Refuses, before any work, an output that would replace an input or another output: each
/// `(option, path)` of `outputs` is compared with every input and every other output, as files
/// (symbolic links, `./` and hard links resolved), so nothing is touched.
pub fn refuse_overlaps(
    outputs: &[(&str, &Path)],
    inputs: &[(&str, &Path)],
) -> Result<(), CliError> {
    for (k, (arg, out)) in outputs.iter().enumerate() {
        let clash = inputs
            .iter()
            .map(|(a, p)| (a, p, "input"))
            .chain(outputs[..k].iter().map(|(a, p)| (a, p, "output")))
            .find(|(_, p, _)| same_file(out, p));
        if let Some((other, path, role)) = clash {
            return Err(CliError::arg(
                arg,
                format!(
                    "{} is also the {role} of {other} ({}); writing it would destroy that file, give another file name",
                    out.display(),
                    path.display()
                ),
            ));
        }
    }
    Ok(())
}

/// Whether `a` and `b` name the same file: the same canonical path, the same inode (hard links),
/// or, for a file not yet there, the same canonical directory and file name.
fn same_file(a: &Path, b: &Path) -> bool {
    if let (Ok(ma), Ok(mb)) = (std::fs::metadata(a), std::fs::metadata(b)) {
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            if (ma.dev(), ma.ino()) == (mb.dev(), mb.ino()) {
                return true;
            }
        }
        #[cfg(not(unix))]
        let _ = (ma, mb);
    }
    let resolved = |p: &Path| {
        std::fs::canonicalize(p).ok().or_else(|| {
            let dir = std::fs::canonicalize(parent_dir(p)).ok()?;
            Some(dir.join(p.file_name()?))
        })
    };
    matches!((resolved(a), resolved(b)), (Some(x), Some(y)) if x == y)
}

/// The extension of the output `path`, one of `allowed` (lower-case, no dot), matched without
/// regard to case; the error names `arg`, the path and the allowed extensions.
pub fn output_extension<'a>(
    arg: &str,
    path: &Path,
    allowed: &[&'a str],
) -> Result<&'a str, CliError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if let Some(found) = allowed.iter().find(|a| ext.as_deref() == Some(**a)) {
        return Ok(found);
    }
    let list: Vec<String> = allowed.iter().map(|a| format!(".{a}")).collect();
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
    let problem = match &ext {
        Some(e) => format!("unknown extension .{e} in {}", path.display()),
        None if name.starts_with('.') => format!(
            "{} is a file name without a stem; give a name before the extension, e.g. out{name}",
            path.display()
        ),
        None => format!("{} has no extension", path.display()),
    };
    Err(CliError::arg(
        arg,
        format!("{problem}; allowed: {}", list.join(", ")),
    ))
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
