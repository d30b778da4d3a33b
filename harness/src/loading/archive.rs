//! Unpacking an FMU archive without trusting it: only the parts an importer needs are written
//! (`modelDescription.xml`, `binaries/<this platform>/`, `resources/`, `documentation/`), every
//! entry must stay inside the target directory, symbolic links, devices and other special
//! files are refused, setuid/setgid bits are dropped, and the total size is capped (counted as
//! the bytes come out of the decompressor, so a lying header cannot get past it).

use crate::Error;
use std::io::{Read, Write};
use std::path::{Component, Path};

/// Default cap on what one FMU may unpack to: 4 GiB.
pub const DEFAULT_MAX_UNPACKED: u64 = 4 << 30;
/// The most a modelDescription.xml may be.
pub const MAX_DESCRIPTION: u64 = 64 << 20;

const S_IFMT: u32 = 0o170000;
const S_IFREG: u32 = 0o100000;
const S_IFDIR: u32 = 0o040000;

fn refuse(path: &Path, message: String) -> Error {
    Error::Load { path: path.to_path_buf(), message }
}

/// What kind of entry an archive member is, from its Unix mode when it has one.
fn check_kind(archive: &Path, name: &str, entry: &zip::read::ZipFile<'_, std::fs::File>) -> Result<(), Error> {
    if entry.is_symlink() {
        return Err(refuse(archive, format!("entry \"{name}\" is a symbolic link; FMU archives may hold only files and folders")));
    }
    if let Some(mode) = entry.unix_mode() {
        let kind = mode & S_IFMT;
        if kind != 0 && kind != S_IFREG && kind != S_IFDIR {
            return Err(refuse(
                archive,
                format!("entry \"{name}\" is a special file (mode {mode:o}); FMU archives may hold only files and folders"),
            ));
        }
    }
    Ok(())
}

/// Whether an FMU's entry (as a path inside the archive) is one the importer unpacks.
pub fn fmu_part(relative: &Path, platform: &str) -> bool {
    let mut parts = relative.components().filter_map(|c| match c {
        Component::Normal(s) => s.to_str(),
        _ => None,
    });
    match (parts.next(), parts.next()) {
        (Some("modelDescription.xml"), None) => true,
        (Some("binaries"), Some(p)) => p == platform,
        (Some("binaries"), None) => true,
        (Some("resources" | "documentation"), _) => true,
        _ => false,
    }
}

/// Unpack the entries of `archive` that `wanted` accepts into `dir`.
pub fn unpack(
    archive: &Path,
    zip: &mut zip::ZipArchive<std::fs::File>,
    dir: &Path,
    limit: u64,
    wanted: impl Fn(&Path) -> bool,
) -> Result<(), Error> {
    // What the entries say they unpack to, before anything is written: a bomb that declares its
    // size is refused with nothing on disk (one that lies is stopped by the count below).
    let (mut declared, mut largest) = (0u64, (0u64, String::new()));
    for i in 0..zip.len() {
        let entry = zip.by_index_raw(i).map_err(|e| refuse(archive, format!("entry #{}: {e}", i + 1)))?;
        if entry.enclosed_name().is_some_and(|n| wanted(&n)) {
            declared = declared.saturating_add(entry.size());
            if entry.size() > largest.0 {
                largest = (entry.size(), entry.name().to_string());
            }
        }
    }
    if declared > limit {
        return Err(refuse(
            archive,
            format!(
                "declares {declared} bytes unpacked (the largest entry \"{}\"), more than the limit of {limit} (see `max_unpacked_size`)",
                largest.1
            ),
        ));
    }
    let mut total: u64 = 0;
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(|e| refuse(archive, format!("entry #{}: {e}", i + 1)))?;
        let name = entry.name().to_string();
        let relative = entry
            .enclosed_name()
            .ok_or_else(|| refuse(archive, format!("entry \"{name}\" is an absolute path or leaves the archive's folder")))?;
        check_kind(archive, &name, &entry)?;
        if !wanted(&relative) {
            continue;
        }
        let target = dir.join(&relative);
        if entry.is_dir() {
            private_dir(&target)?;
            continue;
        }
        if let Some(parent) = target.parent() {
            private_dir(parent)?;
        }
        // Only this user may read or change what is unpacked (another local user must not swap
        // the library before it is loaded), whatever modes the archive stores: 0600, or 0700
        // where the entry is executable; setuid, setgid and sticky bits never survive.
        let executable = entry.unix_mode().is_some_and(|m| m & 0o111 != 0);
        let mut file = private_file(&target, if executable { 0o700 } else { 0o600 }).map_err(|e| match e.kind() {
            std::io::ErrorKind::AlreadyExists => refuse(archive, format!("entry \"{name}\" appears twice")),
            _ => Error::Io { action: "creating", path: target.clone(), cause: e },
        })?;
        // Copy at most what the cap still allows, plus one byte to see that it was exceeded.
        let allowance = limit.saturating_sub(total);
        let copied = std::io::copy(&mut (&mut entry).take(allowance + 1), &mut file)
            .map_err(|e| refuse(archive, format!("unpacking \"{name}\": {e}")))?;
        total += copied;
        if copied > allowance {
            return Err(refuse(
                archive,
                format!("unpacks to more than the limit of {limit} bytes (at \"{name}\"; see `max_unpacked_size`)"),
            ));
        }
        file.flush().map_err(Error::io("writing", &target))?;
    }
    Ok(())
}

/// A folder (and its parents) that only this user may enter.
fn private_dir(path: &Path) -> Result<(), Error> {
    use std::os::unix::fs::DirBuilderExt;
    std::fs::DirBuilder::new().recursive(true).mode(0o700).create(path).map_err(Error::io("creating", path))
}

/// A new file of `mode` (never one that is there: the folder is new).
fn private_file(path: &Path, mode: u32) -> std::io::Result<std::fs::File> {
    use std::os::unix::fs::OpenOptionsExt;
    std::fs::OpenOptions::new().write(true).create_new(true).mode(mode).open(path)
}

/// The model description of an archive, read from the archive itself (nothing unpacked).
pub fn description_text(archive: &Path, zip: &mut zip::ZipArchive<std::fs::File>) -> Result<String, Error> {
    let mut entry = zip.by_name("modelDescription.xml").map_err(|e| refuse(archive, format!("no modelDescription.xml: {e}")))?;
    check_kind(archive, "modelDescription.xml", &entry)?;
    let mut bytes = Vec::new();
    (&mut entry)
        .take(MAX_DESCRIPTION + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| refuse(archive, format!("reading modelDescription.xml: {e}")))?;
    if bytes.len() as u64 > MAX_DESCRIPTION {
        return Err(refuse(archive, format!("modelDescription.xml is larger than {} MiB", MAX_DESCRIPTION >> 20)));
    }
    String::from_utf8(bytes).map_err(|e| refuse(archive, format!("modelDescription.xml is not UTF-8: {e}")))
}

/// Open an FMU or SSP archive: a regular file that is a zip archive.
pub fn open(path: &Path) -> Result<zip::ZipArchive<std::fs::File>, Error> {
    let metadata = std::fs::metadata(path).map_err(Error::io("opening", path))?;
    if !metadata.is_file() {
        let what = if metadata.is_dir() { "a directory" } else { "not a regular file" };
        return Err(refuse(path, format!("is {what}, not an archive")));
    }
    let file = std::fs::File::open(path).map_err(Error::io("opening", path))?;
    zip::ZipArchive::new(file).map_err(|e| refuse(path, format!("not a zip archive: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn what_is_unpacked_only_its_user_may_change_whatever_modes_the_archive_stores() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("modes.fmu");
        let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        let options = |mode| zip::write::SimpleFileOptions::default().unix_permissions(mode);
        for (name, mode) in [("binaries/linux64/M.so", 0o6777), ("resources/world.txt", 0o666), ("resources/sub/x.txt", 0o644)] {
            zip.start_file(name, options(mode)).unwrap();
            zip.write_all(b"\x7fELF").unwrap();
        }
        zip.finish().unwrap();
        let out = dir.path().join("out");
        unpack(&path, &mut open(&path).unwrap(), &out, 1 << 20, |p| fmu_part(p, "linux64")).unwrap();
        let mode = |p: &str| std::fs::metadata(out.join(p)).unwrap().permissions().mode() & 0o7777;
        assert_eq!(mode("binaries/linux64/M.so"), 0o700, "a world-writable setuid library");
        assert_eq!(mode("resources/world.txt"), 0o600);
        for folder in ["binaries", "binaries/linux64", "resources/sub"] {
            assert_eq!(mode(folder), 0o700, "{folder}");
        }
    }

    #[test]
    fn an_archive_that_declares_more_than_the_cap_is_refused_before_anything_is_written() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bomb.fmu");
        let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        let deflate = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
        zip.start_file("resources/zeros.bin", deflate).unwrap();
        zip.write_all(&vec![0u8; 4 << 20]).unwrap();
        zip.finish().unwrap();
        let out = dir.path().join("out");
        let e = unpack(&path, &mut open(&path).unwrap(), &out, 1 << 20, |p| fmu_part(p, "linux64")).unwrap_err().to_string();
        assert!(
            e.contains("declares 4194304 bytes unpacked (the largest entry \"resources/zeros.bin\"), more than the limit of 1048576"),
            "{e}"
        );
        assert!(!out.join("resources").exists(), "written before it was refused");
    }

    #[test]
    fn only_what_an_importer_needs_is_wanted() {
        for (path, expected) in [
            ("modelDescription.xml", true),
            ("binaries/linux64/M.so", true),
            ("binaries/win64/M.dll", false),
            ("resources/data.txt", true),
            ("documentation/index.html", true),
            ("sources/model.c", false),
            ("extra/anything", false),
        ] {
            assert_eq!(fmu_part(Path::new(path), "linux64"), expected, "{path}");
        }
    }
}
