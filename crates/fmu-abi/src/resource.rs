//! FMI 2.0 passes the resources folder as a URI (`file:///C:/x`, `file:/x`, `file://host/x`,
//! percent-encoded); FMI 3.0 passes a native path. This turns the former into the latter.

use std::path::PathBuf;

/// The local path of an FMI 2.0 `fmuResourceLocation`.
pub fn path_from_uri(uri: &str) -> Result<PathBuf, String> {
    let rest = uri.strip_prefix("file:").ok_or_else(|| format!("fmuResourceLocation \"{uri}\" is not a file: URI"))?;
    // file:///path and file://localhost/path have an (empty) authority; file:/path has none.
    let path = match rest.strip_prefix("//") {
        Some(after) => {
            let slash = after.find('/').unwrap_or(after.len());
            let host = &after[..slash];
            if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
                return Err(format!("fmuResourceLocation \"{uri}\" names a remote host \"{host}\""));
            }
            &after[slash..]
        }
        None => rest,
    };
    let decoded = percent_decode(path).ok_or_else(|| format!("fmuResourceLocation \"{uri}\" has a bad %-escape"))?;
    // A Windows drive path arrives as /C:/x.
    let native = match decoded.as_bytes() {
        [b'/', d, b':', ..] if d.is_ascii_alphabetic() && cfg!(windows) => decoded[1..].to_string(),
        _ => decoded,
    };
    Ok(PathBuf::from(native))
}

fn percent_decode(s: &str) -> Option<String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_uri_forms_of_fmi2_all_give_the_same_path() {
        for uri in ["file:///tmp/a%20b/resources", "file:/tmp/a%20b/resources", "file://localhost/tmp/a%20b/resources"] {
            assert_eq!(path_from_uri(uri).unwrap(), PathBuf::from("/tmp/a b/resources"), "{uri}");
        }
    }

    #[test]
    fn other_schemes_hosts_and_bad_escapes_are_refused() {
        assert!(path_from_uri("http://x/y").unwrap_err().contains("not a file: URI"));
        assert!(path_from_uri("file://server/share").unwrap_err().contains("remote host"));
        assert!(path_from_uri("file:///tmp/%zz").unwrap_err().contains("%-escape"));
        assert!(path_from_uri("file:///tmp/%4").is_err());
    }

    #[test]
    fn utf8_escapes_decode() {
        assert_eq!(path_from_uri("file:///tmp/%C3%A9").unwrap(), PathBuf::from("/tmp/é"));
    }
}
