//! The FMU's `resources` directory as the importer names it at instantiation.
//!
//! FMI 2.0 (`fmi2Instantiate`, `fmuResourceLocation`) passes a URI (RFC 3986), in practice a
//! `file:` URI (RFC 8089) of the unpacked `resources` folder: `file:///C:/tmp/fmu/resources`,
//! `file:/tmp/fmu/resources`, `file://localhost/tmp/fmu/resources`, with reserved characters
//! percent-encoded. FMI 3.0 (`fmi3InstantiateCoSimulation` / `…ModelExchange`, `resourcePath`)
//! passes a native absolute path instead. [`fmi2_resource_dir`] and [`fmi3_resource_dir`] turn
//! them into a local path, `None` where there is none (NULL, empty, another scheme or host, a
//! malformed escape): a model that needs its resources then falls back on its own rules.
#![forbid(unsafe_code)]

use std::path::PathBuf;

/// The local directory of an FMI 2.0 `fmuResourceLocation`: the path of a `file:` URI with an
/// empty or `localhost` authority, percent-decoded; on Windows without the `/` before a drive
/// letter (`file:///C:/x` is `C:/x`). `None` for another scheme or host, an invalid
/// percent-escape, a path that is not UTF-8 once decoded, or an empty path.
pub fn fmi2_resource_dir(uri: &str) -> Option<PathBuf> {
    let scheme_len = uri.find(':')?;
    if !uri[..scheme_len].eq_ignore_ascii_case("file") {
        return None;
    }
    let rest = &uri[scheme_len + 1..];
    let path = match rest.strip_prefix("//") {
        Some(after) => {
            let slash = after.find('/')?;
            let host = &after[..slash];
            if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
                return None;
            }
            &after[slash..]
        }
        None => rest,
    };
    if !path.starts_with('/') {
        return None;
    }
    let decoded = percent_decode(path)?;
    Some(PathBuf::from(strip_drive_slash(&decoded)))
}

/// The local directory of an FMI 3.0 `resourcePath` (a native path; `None` when empty).
pub fn fmi3_resource_dir(path: &str) -> Option<PathBuf> {
    (!path.is_empty()).then(|| PathBuf::from(path))
}

/// `%XX` escapes decoded (RFC 3986 §2.1); `None` for a malformed escape or bytes that are not
/// UTF-8 once decoded.
fn percent_decode(s: &str) -> Option<String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = s.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// `/C:/x` → `C:/x` on Windows (a drive letter after the URI path's leading slash); unchanged
/// elsewhere, where `/C:/x` is a valid absolute path.
fn strip_drive_slash(path: &str) -> &str {
    let b = path.as_bytes();
    let drive = b.len() >= 3 && b[0] == b'/' && b[1].is_ascii_alphabetic() && b[2] == b':';
    if cfg!(windows) && drive {
        &path[1..]
    } else {
        path
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uris_in_the_forms_importers_pass() {
        let p = |s: &str| fmi2_resource_dir(s).map(|p| p.to_string_lossy().into_owned());
        assert_eq!(
            p("file:///tmp/fmu/resources").as_deref(),
            Some("/tmp/fmu/resources")
        );
        assert_eq!(
            p("file:/tmp/fmu/resources/").as_deref(),
            Some("/tmp/fmu/resources/")
        );
        assert_eq!(p("file://localhost/tmp/r").as_deref(), Some("/tmp/r"));
        assert_eq!(p("FILE:///tmp/r").as_deref(), Some("/tmp/r"));
        assert_eq!(p("file:///tmp/a%20b/%C3%A9").as_deref(), Some("/tmp/a b/é"));
        if cfg!(windows) {
            assert_eq!(
                p("file:///C:/fmu/resources").as_deref(),
                Some("C:/fmu/resources")
            );
        } else {
            assert_eq!(
                p("file:///C:/fmu/resources").as_deref(),
                Some("/C:/fmu/resources")
            );
        }
    }

    #[test]
    fn anything_else_names_no_directory() {
        for bad in [
            "",
            "/tmp/r",
            "tmp/r",
            "http://example.com/r",
            "file://server/share/r",
            "file:relative/r",
            "file://",
            "file:///tmp/%zz",
            "file:///tmp/%4",
            "file:///tmp/%FF",
        ] {
            assert_eq!(fmi2_resource_dir(bad), None, "{bad}");
        }
        assert_eq!(fmi3_resource_dir(""), None);
        assert_eq!(
            fmi3_resource_dir("/tmp/fmu/resources/"),
            Some(PathBuf::from("/tmp/fmu/resources/"))
        );
    }
}
