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
            std::fs::create_dir_all(&target).map_err(Error::io("creating", &target))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).map_err(Error::io("creating", parent))?;
        }
        let mut file = std::fs::File::create(&target).map_err(Error::io("creating", &target))?;
        // Copy at most what the cap still allows, plus one byte to see that it was exceeded.
        let allowance = limit.saturating_sub(total);
        let copied = std::io::copy(&mut (&mut entry).take(allowance + 1), &mut file)
            .map_err(|e| refuse(archive, format!("unpacking \"{name}\": {e}")))?;
        total += copied;
        if copied > allowance {
            return Err(refuse(
                archive,
                format!("unpacks to more than the limit of {limit} bytes (at \"{name}\"; see --max-unpacked-size)"),
            ));
        }
        file.flush().map_err(Error::io("writing", &target))?;
        // Executable bits survive (binaries), setuid, setgid and sticky never do.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = entry.unix_mode().map_or(0o644, |m| (m & 0o777) | 0o600);
            std::fs::set_permissions(&target, std::fs::Permissions::from_mode(mode))
                .map_err(Error::io("setting the permissions of", &target))?;
        }
    }
    Ok(())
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
    fn setuid_and_setgid_bits_are_dropped_and_executable_bits_kept() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("suid.fmu");
        let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        zip.start_file("binaries/linux64/M.so", zip::write::SimpleFileOptions::default().unix_permissions(0o6755)).unwrap();
        zip.write_all(b"\x7fELF").unwrap();
        zip.finish().unwrap();
        let out = dir.path().join("out");
        unpack(&path, &mut open(&path).unwrap(), &out, 1 << 20, |p| fmu_part(p, "linux64")).unwrap();
        let mode = std::fs::metadata(out.join("binaries/linux64/M.so")).unwrap().permissions().mode();
        assert_eq!(mode & 0o7777, 0o755, "{mode:o}");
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
