//! An output never destroys anything: where a result file is written.
//!
//! A result goes first to `<target>.partial`, created exclusively beside the target (a file of
//! that name left by a run that died is removed first, and a symbolic link there is removed,
//! never followed), and is renamed onto the target when the run ends. While it is written, the
//! target is locked (`flock` on `.<name>.lock` beside it, released when its holder dies), so a
//! second writer of the same output is refused instead of mixing its rows in. The target itself
//! must be a regular file or nothing: a character device (`/dev/null`, `/dev/full`) is written
//! to directly and never replaced, anything else (a folder, a FIFO, a socket, a block device, a
//! symbolic link unless forced) is refused, and so is a target that is the same file as one of
//! the run's inputs.

use crate::Error;
use std::fs::{File, OpenOptions};
use std::os::unix::fs::{FileTypeExt, MetadataExt, OpenOptionsExt};
use std::path::{Path, PathBuf};

/// What to check an output against.
#[derive(Clone, Copy, Debug, Default)]
pub struct Rules<'a> {
    /// The files the run reads: the output may be none of them.
    pub inputs: &'a [&'a Path],
    /// A symbolic link as the target is followed (its file replaced) instead of refused.
    pub follow_links: bool,
}

/// An output being written: the file to write, and how it reaches its name.
#[derive(Debug)]
pub struct Output {
    target: PathBuf,
    /// `<target>.partial` (renamed onto the target at `commit`), or `None` for a device.
    partial: Option<PathBuf>,
    file: Option<File>,
    /// The lock beside the target, held until the output is committed or dropped.
    lock: Option<(PathBuf, File)>,
}

fn refuse(path: &Path, message: impl Into<String>) -> Error {
    Error::Output { path: path.to_path_buf(), message: message.into() }
}

/// The file's identity (device and inode), following links; `None` if it does not exist.
fn identity(path: &Path) -> Option<(u64, u64)> {
    std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
}

fn kind(file_type: std::fs::FileType) -> &'static str {
    if file_type.is_dir() {
        "a folder"
    } else if file_type.is_fifo() {
        "a FIFO"
    } else if file_type.is_socket() {
        "a socket"
    } else if file_type.is_block_device() {
        "a block device"
    } else if file_type.is_symlink() {
        "a symbolic link"
    } else {
        "not a regular file"
    }
}

impl Output {
    /// Whether `target` may be written by the rules above (what `create` checks first), so a
    /// command can refuse before it loads anything. Gives the file to write (a link resolved
    /// where followed) and whether it is a device.
    pub fn check(target: &Path, rules: Rules<'_>) -> Result<(PathBuf, bool), Error> {
        let mut target = target.to_path_buf();
        match std::fs::symlink_metadata(&target) {
            Ok(m) if m.file_type().is_symlink() && !rules.follow_links => {
                return Err(refuse(&target, "is a symbolic link: refusing to replace what it points to (`follow_links` writes there)"));
            }
            Ok(m) if m.file_type().is_symlink() => target = target.canonicalize().map_err(Error::io("resolving", &target))?,
            _ => {}
        }
        if let Some(id) = identity(&target) {
            if let Some(input) = rules.inputs.iter().find(|p| identity(p) == Some(id)) {
                return Err(refuse(&target, format!("is the same file as the run's input {}: refusing to overwrite it", input.display())));
            }
        }
        match std::fs::metadata(&target) {
            Ok(m) if m.file_type().is_char_device() => Ok((target, true)),
            Ok(m) if !m.file_type().is_file() => {
                Err(refuse(&target, format!("is {}: an output is written to a regular file or a character device", kind(m.file_type()))))
            }
            _ => Ok((target, false)),
        }
    }

    /// Opens `target` for writing by the rules above, through `<target>.partial`.
    pub fn create(target: &Path, rules: Rules<'_>) -> Result<Output, Error> {
        Self::create_as(target, rules, Self::PARTIAL)
    }

    /// What a result is written as until it is committed: `<target>.partial`.
    pub const PARTIAL: &'static str = ".partial";

    /// Where `create` writes `target`'s rows while the run goes on (the target itself for a
    /// device).
    pub fn in_progress_of(target: &Path) -> PathBuf {
        match std::fs::metadata(target) {
            Ok(m) if m.file_type().is_char_device() => target.to_path_buf(),
            _ => {
                let mut partial = target.as_os_str().to_owned();
                partial.push(Self::PARTIAL);
                PathBuf::from(partial)
            }
        }
    }

    /// The same through `<target><suffix>`: for a target whose `.partial` is already a file of
    /// its own (a campaign's journal, which the table replaces only once it is written).
    pub fn create_as(target: &Path, rules: Rules<'_>, suffix: &str) -> Result<Output, Error> {
        let (target, device) = Self::check(target, rules)?;
        if device {
            // Written as it is: /dev/null discards, /dev/full fails the first write loudly.
            let file = OpenOptions::new().write(true).open(&target).map_err(Error::io("opening", &target))?;
            return Ok(Output { target, partial: None, file: Some(file), lock: None });
        }
        let lock = Self::lock(&target)?;
        let mut partial = target.as_os_str().to_owned();
        partial.push(suffix);
        let partial = PathBuf::from(partial);
        match std::fs::symlink_metadata(&partial) {
            // Left by a run that died (this one holds the lock): a file, or a link, which goes
            // without touching what it points to.
            Ok(m) if m.file_type().is_file() || m.file_type().is_symlink() => {
                std::fs::remove_file(&partial).map_err(Error::io("removing the earlier", &partial))?
            }
            Ok(m) => return Err(refuse(&partial, format!("is {}: remove it to write {}", kind(m.file_type()), target.display()))),
            Err(_) => {}
        }
        let file = OpenOptions::new()
            .write(true)
            .create_new(true)
            .mode(0o644)
            .custom_flags(libc::O_NOFOLLOW)
            .open(&partial)
            .map_err(Error::io("creating", &partial))?;
        Ok(Output { target, partial: Some(partial), file: Some(file), lock: Some(lock) })
    }

    /// `flock` on `.<name>.lock` beside the target: refused at once while another process holds
    /// it. A lock file that was removed and made anew between our open and our lock is taken
    /// again (its holder committed in between).
    fn lock(target: &Path) -> Result<(PathBuf, File), Error> {
        let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let path = target.with_file_name(format!(".{name}.lock"));
        for _ in 0..3 {
            let file = OpenOptions::new()
                .read(true)
                .write(true)
                .create(true)
                .truncate(false)
                .mode(0o600)
                .custom_flags(libc::O_NOFOLLOW)
                .open(&path)
                .map_err(Error::io("creating the lock", &path))?;
            use std::os::fd::AsRawFd;
            // SAFETY: flock on a descriptor this function owns; it has no memory effects.
            if unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) } != 0 {
                return Err(refuse(
                    target,
                    format!("another process is writing it (it holds {}): refusing to mix two runs in one file", path.display()),
                ));
            }
            let held = file.metadata().map(|m| (m.dev(), m.ino())).ok();
            if held.is_some() && held == identity(&path) {
                return Ok((path, file));
            }
        }
        Err(refuse(target, format!("its lock {} keeps changing", path.display())))
    }

    /// Writes `bytes` as the whole of `target` by the rules above (a report's page, a script):
    /// the file appears complete or not at all.
    pub fn write(target: &Path, rules: Rules<'_>, bytes: impl AsRef<[u8]>) -> Result<(), Error> {
        use std::io::Write;
        let mut output = Self::create(target, rules)?;
        let mut file = output.file()?;
        file.write_all(bytes.as_ref()).map_err(Error::io("writing", output.in_progress()))?;
        drop(file);
        output.commit()
    }

    /// The file to write.
    pub fn file(&mut self) -> Result<File, Error> {
        self.file.take().ok_or_else(|| refuse(&self.target, "was opened once already"))
    }

    /// Where the rows are while the run goes on (the target itself for a device).
    pub fn in_progress(&self) -> &Path {
        self.partial.as_deref().unwrap_or(&self.target)
    }

    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Gives the written file its name and lets the lock go; once (a second call, also after a
    /// failed rename, does nothing).
    pub fn commit(&mut self) -> Result<(), Error> {
        if let Some(partial) = self.partial.take() {
            std::fs::rename(&partial, &self.target).map_err(Error::io("renaming the results to", &self.target))?;
        }
        self.release();
        Ok(())
    }

    /// Nothing was written: the `.partial` file removed and the lock let go (the target as it
    /// was).
    pub fn abandon(&mut self) {
        if let Some(partial) = self.partial.take() {
            let _ = std::fs::remove_file(partial);
        }
        self.release();
    }

    fn release(&mut self) {
        if let Some((path, file)) = self.lock.take() {
            // Removed while still held, so that no one takes a lock on a file about to go.
            let _ = std::fs::remove_file(path);
            drop(file);
        }
    }
}

impl Drop for Output {
    fn drop(&mut self) {
        self.release();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn write(path: &Path, rules: Rules<'_>, text: &str) -> Result<(), Error> {
        let mut out = Output::create(path, rules)?;
        out.file()?.write_all(text.as_bytes()).map_err(Error::io("writing", path))?;
        out.commit()
    }

    #[test]
    fn a_result_reaches_its_name_only_when_committed() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("o.csv");
        std::fs::write(&target, "old").unwrap();
        let mut out = Output::create(&target, Rules::default()).unwrap();
        out.file().unwrap().write_all(b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "old");
        assert_eq!(out.in_progress(), dir.path().join("o.csv.partial"));
        out.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        assert!(!dir.path().join(".o.csv.lock").exists() && !dir.path().join("o.csv.partial").exists());
    }

    #[test]
    fn a_second_writer_is_refused_while_the_first_holds_the_output() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("o.csv");
        let first = Output::create(&target, Rules::default()).unwrap();
        let second = Output::create(&target, Rules::default()).unwrap_err().to_string();
        assert!(second.contains("another process is writing it"), "{second}");
        drop(first);
        write(&target, Rules::default(), "x").unwrap();
    }

    #[test]
    fn a_link_left_at_the_partial_name_is_removed_not_followed() {
        let dir = tempfile::tempdir().unwrap();
        let precious = dir.path().join("system.ssd");
        std::fs::write(&precious, "<ssd/>").unwrap();
        std::os::unix::fs::symlink(&precious, dir.path().join("o.csv.partial")).unwrap();
        write(&dir.path().join("o.csv"), Rules::default(), "rows").unwrap();
        assert_eq!(std::fs::read_to_string(&precious).unwrap(), "<ssd/>");
        assert_eq!(std::fs::read_to_string(dir.path().join("o.csv")).unwrap(), "rows");
    }

    #[test]
    fn an_input_a_folder_a_fifo_or_a_link_is_refused_by_name() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("in.csv");
        std::fs::write(&input, "time\n0\n").unwrap();
        let inputs = [input.as_path()];
        let e = write(&input, Rules { inputs: &inputs, follow_links: false }, "x").unwrap_err().to_string();
        assert!(e.contains("the same file as the run's input") && e.contains("in.csv"), "{e}");
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink(&input, &link).unwrap();
        let e = write(&link, Rules { inputs: &inputs, follow_links: true }, "x").unwrap_err().to_string();
        assert!(e.contains("the same file as the run's input"), "a link to an input: {e}");
        let e = write(&link, Rules::default(), "x").unwrap_err().to_string();
        assert!(e.contains("is a symbolic link"), "{e}");
        let e = write(dir.path(), Rules::default(), "x").unwrap_err().to_string();
        assert!(e.contains("is a folder"), "{e}");
        let fifo = dir.path().join("fifo");
        let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
        // SAFETY: mkfifo on a NUL-terminated path of this test's own folder.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        let e = write(&fifo, Rules::default(), "x").unwrap_err().to_string();
        assert!(e.contains("is a FIFO"), "{e}");
        assert_eq!(std::fs::read_to_string(&input).unwrap(), "time\n0\n");
    }
}
