//! `fmuResourceLocation` and other `file:` URIs as local paths (RFC 8089), decoded once
//! here for every model, with a message that says what is wrong when there is no
//! local folder.
//!
//! Windows differs from POSIX in one rule only: `file:///C:/x` is the path `C:/x`,
//! not `/C:/x` (RFC 8089 Appendix E.2). [`file_uri_to_path_on`] takes the platform
//! as an argument so that both rules are tested on any host.

use std::path::PathBuf;

/// Is `s` a URI, i.e. does it begin with a scheme (`alpha *( alpha / digit / "+" /
/// "-" / "." ) ":"`)? A Windows drive (`C:`) looks like one and is told apart by the
/// caller.
fn scheme(s: &str) -> Option<&str> {
    let end = s.find(':')?;
    let name = &s[..end];
    let mut chars = name.chars();
    let first = chars.next()?;
    (first.is_ascii_alphabetic()
        && chars.all(|c| c.is_ascii_alphanumeric() || matches!(c, '+' | '-' | '.')))
    .then_some(name)
}

/// `C:`, `C:/…` or `C:\…`: a drive-letter path (`|` is the old URI spelling of `:`).
fn is_drive(s: &str) -> bool {
    let b = s.as_bytes();
    b.len() >= 2
        && b[0].is_ascii_alphabetic()
        && matches!(b[1], b':' | b'|')
        && (b.len() == 2 || matches!(b[2], b'/' | b'\\'))
}

/// The local path of a `file:` URI on this platform; see [`file_uri_to_path_on`].
pub fn file_uri_to_path(uri: &str) -> Result<PathBuf, String> {
    file_uri_to_path_on(uri, cfg!(windows)).map(PathBuf::from)
}

/// The local path of the `file:` URI `uri` (`file:///a/b`, `file://localhost/a/b`,
/// `file:/a/b`, percent-escapes decoded as UTF-8); on `windows`, a drive letter after
/// the authority loses its leading slash (`file:///C:/a` is `C:/a`). An error says
/// what is wrong: another scheme, a remote host, a bad or non-UTF-8 escape, an empty
/// path.
pub fn file_uri_to_path_on(uri: &str, windows: bool) -> Result<String, String> {
    let Some(rest) = uri
        .get(..5)
        .filter(|s| s.eq_ignore_ascii_case("file:"))
        .map(|_| &uri[5..])
    else {
        return Err(match scheme(uri) {
            Some(s) => format!("scheme '{s}:' is not a local folder (only file: URIs are)"),
            None => "is not a file: URI".to_owned(),
        });
    };
    let path = match rest.strip_prefix("//") {
        Some(auth_path) => {
            let slash = auth_path.find('/').unwrap_or(auth_path.len());
            let (host, path) = auth_path.split_at(slash);
            if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
                return Err(format!(
                    "names the remote host '{host}'; only local files can be read"
                ));
            }
            path
        }
        None => rest,
    };
    let decoded = percent_decode(path)?;
    let decoded = if windows {
        // RFC 8089 E.2: "/C:/x" is the drive path "C:/x".
        match decoded.strip_prefix('/') {
            Some(d) if is_drive(d) => d.replacen('|', ":", 1),
            _ if is_drive(&decoded) => decoded.replacen('|', ":", 1),
            _ => decoded,
        }
    } else {
        decoded
    };
    if decoded.is_empty() {
        return Err("has an empty path".to_owned());
    }
    Ok(decoded)
}

/// Decode `%XX` escapes; the result must be UTF-8.
fn percent_decode(s: &str) -> Result<String, String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let byte = s
                .get(i + 1..i + 3)
                .and_then(|hex| u8::from_str_radix(hex, 16).ok())
                .ok_or_else(|| {
                    let bad: String = s[i..].chars().take(3).collect();
                    format!("has a malformed percent-escape '{bad}'")
                })?;
            out.push(byte);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| "is not UTF-8 after percent-decoding".to_owned())
}

/// The FMU's resources folder from `fmuResourceLocation` as fmi2Instantiate got it
/// (`None`: NULL): a `file:` URI, or a plain local path (some masters pass one). The
/// error says what is wrong, for the message of whatever needed the folder.
pub fn resources_dir(location: Option<&[u8]>) -> Result<PathBuf, String> {
    resources_dir_on(location, cfg!(windows)).map(PathBuf::from)
}

/// [`resources_dir`] with the platform's rule given (see [`file_uri_to_path_on`]).
pub fn resources_dir_on(location: Option<&[u8]>, windows: bool) -> Result<String, String> {
    let Some(bytes) = location else {
        return Err("fmuResourceLocation is NULL".to_owned());
    };
    let Ok(text) = std::str::from_utf8(bytes) else {
        return Err(format!(
            "fmuResourceLocation {:?} is not UTF-8",
            String::from_utf8_lossy(bytes)
        ));
    };
    if text.is_empty() {
        return Err("fmuResourceLocation is empty".to_owned());
    }
    let plain = scheme(text).is_none() || (windows && is_drive(text));
    if plain {
        return Ok(text.to_owned());
    }
    file_uri_to_path_on(text, windows).map_err(|why| format!("fmuResourceLocation '{text}' {why}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn posix(s: &str) -> Result<String, String> {
        resources_dir_on(Some(s.as_bytes()), false)
    }

    fn win(s: &str) -> Result<String, String> {
        resources_dir_on(Some(s.as_bytes()), true)
    }

    #[test]
    fn posix_locations() {
        assert_eq!(
            posix("file:///tmp/x/resources/").unwrap(),
            "/tmp/x/resources/"
        );
        assert_eq!(posix("file://localhost/tmp/a%20b").unwrap(), "/tmp/a b");
        assert_eq!(posix("FILE:/tmp/r").unwrap(), "/tmp/r");
        assert_eq!(posix("/plain/dir").unwrap(), "/plain/dir");
        // On POSIX the drive rule does not apply: the path is as written.
        assert_eq!(posix("file:///C:/x").unwrap(), "/C:/x");
    }

    #[test]
    fn windows_drive_letters_lose_the_leading_slash() {
        assert_eq!(
            win("file:///C:/Users/a%20b/fmu/resources").unwrap(),
            "C:/Users/a b/fmu/resources"
        );
        assert_eq!(win("file://localhost/D:/r").unwrap(), "D:/r");
        assert_eq!(win("file:/C|/r").unwrap(), "C:/r");
        assert_eq!(win("file:C:/r").unwrap(), "C:/r");
        assert_eq!(win("C:\\fmu\\resources").unwrap(), "C:\\fmu\\resources");
        assert_eq!(win("file:///tmp/r").unwrap(), "/tmp/r");
    }

    #[test]
    fn each_failure_says_what_is_wrong() {
        let cases: [(Option<&[u8]>, &str); 7] = [
            (None, "is NULL"),
            (Some(b""), "is empty"),
            (Some(b"file:///r\xff"), "not UTF-8"),
            (
                Some(b"http://example.org/r"),
                "scheme 'http:' is not a local folder",
            ),
            (Some(b"file://server/share"), "remote host 'server'"),
            (Some(b"file:///bad%zz"), "malformed percent-escape '%zz'"),
            (Some(b"file:///bad%ff"), "not UTF-8 after percent-decoding"),
        ];
        for (loc, want) in cases {
            for windows in [false, true] {
                let e = resources_dir_on(loc, windows).unwrap_err();
                assert!(e.contains(want), "{loc:?}: {e}");
                assert!(e.contains("fmuResourceLocation"), "{loc:?}: {e}");
            }
        }
    }

    #[test]
    fn a_file_value_may_be_a_uri() {
        assert_eq!(
            file_uri_to_path_on("file:///data/w%231.csv", false).unwrap(),
            "/data/w#1.csv"
        );
        assert!(
            file_uri_to_path_on("file://", false)
                .unwrap_err()
                .contains("empty path")
        );
        assert!(
            file_uri_to_path_on("w.csv", false)
                .unwrap_err()
                .contains("not a file: URI")
        );
    }
}
