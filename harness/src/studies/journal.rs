//! A campaign's journal: each finished run's row appended as it comes (`<table>.partial`
//! beside the table), so that a killed campaign resumes where it stopped.
//!
//! The first line is the campaign's fingerprint (its provenance); each row after it carries a
//! CRC-32 of the fingerprint and the row, so that a row edited, damaged or copied from another
//! campaign's journal is not taken as run. Only a line cut by the kill (the last, without its
//! newline) is dropped; any other that is not as written is an error naming its line.

use crate::Error;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// An open journal, appended to from the campaign's threads.
pub struct Journal {
    path: PathBuf,
    fingerprint: String,
    file: Mutex<File>,
}

/// A journal line's checksum.
fn checksum(fingerprint: &str, row: &str) -> String {
    let mut crc = crc32fast::Hasher::new();
    crc.update(fingerprint.as_bytes());
    crc.update(b"\n");
    crc.update(row.as_bytes());
    format!("{:08x}", crc.finalize())
}

/// A row as the journal holds it: its checksum, a tab, the row (with its newline).
fn line(fingerprint: &str, row: &str) -> String {
    format!("{}\t{row}", checksum(fingerprint, row))
}

impl Journal {
    /// The journal at `path` for the campaign of `fingerprint` and `total` runs: the rows a
    /// killed campaign of the same fingerprint left there (by run number), the file rewritten
    /// to hold just those and opened for appending. A journal of another campaign is an error,
    /// unless it holds no row; so is one that is not a regular file (a link there is never
    /// followed: rewriting it would write through the link).
    pub fn resume(path: &Path, fingerprint: &str, total: usize) -> Result<(Journal, Vec<Option<String>>), Error> {
        let refuse = |message: String| Error::Output { path: path.to_path_buf(), message };
        let mut rows = vec![None; total];
        if let Ok(m) = std::fs::symlink_metadata(path) {
            if !m.file_type().is_file() {
                return Err(refuse("the campaign's journal is not a regular file (a link, a folder, a device): remove it".into()));
            }
        }
        if path.exists() {
            let text = std::fs::read_to_string(path).map_err(Error::io("reading", path))?;
            let mut lines = text.split_inclusive('\n');
            let same = lines.next().map(str::trim_end) == Some(fingerprint);
            if !same && text.lines().nth(1).is_some() {
                return Err(refuse(
                    "is a journal from another campaign (its spec, FMUs, harness or wall-time column differ): delete it, or write the table elsewhere"
                        .into(),
                ));
            }
            for (k, text) in lines.enumerate().filter(|(_, l)| same && l.ends_with('\n')) {
                let bad = |why: String| Error::Data {
                    file: path.display().to_string(),
                    line: Some(k + 2),
                    message: format!("{why}: {:?} (delete the journal to run the campaign again)", text.trim_end()),
                };
                let (sum, row) = text.split_once('\t').ok_or_else(|| bad("a journal line without its checksum".into()))?;
                if sum != checksum(fingerprint, row) {
                    return Err(bad("a journal line whose checksum does not match (edited or damaged)".into()));
                }
                let index = row.split(',').next().and_then(|i| i.parse::<usize>().ok()).filter(|i| *i < total);
                let index = index.ok_or_else(|| bad(format!("a row without a run number below {total}")))?;
                rows[index] = Some(row.to_string());
            }
        }
        let mut text = format!("{fingerprint}\n");
        rows.iter().flatten().for_each(|r| text.push_str(&line(fingerprint, r)));
        std::fs::write(path, text).map_err(Error::io("writing", path))?;
        let file = std::fs::OpenOptions::new().append(true).open(path).map_err(Error::io("opening", path))?;
        Ok((Journal { path: path.to_path_buf(), fingerprint: fingerprint.to_string(), file: Mutex::new(file) }, rows))
    }

    /// Append a finished run's row (with its newline), flushed at once.
    pub fn append(&self, row: &str) -> std::io::Result<()> {
        let mut file = self.file.lock().unwrap_or_else(|p| p.into_inner());
        file.write_all(line(&self.fingerprint, row).as_bytes()).and_then(|()| file.flush())
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The campaign's table is written: the journal goes.
    pub fn remove(self) -> Result<(), Error> {
        std::fs::remove_file(&self.path).map_err(Error::io("removing", &self.path))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rows appended are resumed; a torn last line is dropped; an edited one is refused naming
    /// its line; another campaign's journal is refused.
    #[test]
    fn a_journal_resumes_its_own_rows_and_refuses_what_it_did_not_write() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv.partial");
        let (journal, rows) = Journal::resume(&path, "# a", 3).unwrap();
        assert_eq!(rows, [None, None, None]);
        journal.append("2,x\n").unwrap();
        journal.append("0,y\n").unwrap();
        drop(journal);
        std::fs::OpenOptions::new().append(true).open(&path).unwrap().write_all(b"0000\t1,tor").unwrap();
        let (_, rows) = Journal::resume(&path, "# a", 3).unwrap();
        assert_eq!(rows, [Some("0,y\n".into()), None, Some("2,x\n".into())]);
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::write(&path, text.replace("2,x", "2,z")).unwrap();
        let e = Journal::resume(&path, "# a", 3).err().unwrap().to_string();
        assert!(e.contains("t.csv.partial:3: a journal line whose checksum does not match"), "{e}");
        let e = Journal::resume(&path, "# b", 3).err().unwrap().to_string();
        assert!(e.contains("from another campaign"), "{e}");
    }
}
