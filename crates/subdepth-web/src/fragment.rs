//! Percent-encoding of permalink values (the URL fragment of [`crate::model::Settings`]).

const KEEP: &str = "-._~/,;()*!:";

/// Percent-encodes what a fragment value must not carry raw (`&`, `=`, `#`, `%`, `+`, space, …).
pub fn encode(text: &str) -> String {
    let mut out = String::new();
    for b in text.bytes() {
        if b.is_ascii_alphanumeric() || KEEP.as_bytes().contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// Undoes [`encode`] (malformed escapes are kept as they are; `+` stays `+`).
pub fn decode(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%'
            && i + 2 < bytes.len()
            && let (Some(h), Some(l)) = (hex(bytes[i + 1]), hex(bytes[i + 2]))
        {
            let v = h * 16 + l;
            out.push(v);
            i += 3;
            continue;
        }
        out.push(bytes[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The `key=value` pairs of a permalink fragment (with or without `#`), decoded, in order (a
/// bare `key` has the value `""`).
///
/// ```
/// use subdepth_web::fragment::pairs;
/// assert_eq!(
///     pairs("#scheme=dlg4&eps=1e-3,%201e-5&both"),
///     [("scheme".into(), "dlg4".into()), ("eps".into(), "1e-3, 1e-5".into()), ("both".into(), String::new())]
/// );
/// ```
pub fn pairs(fragment: &str) -> Vec<(String, String)> {
    let fragment = fragment.strip_prefix('#').unwrap_or(fragment);
    fragment
        .split('&')
        .filter(|p| !p.is_empty())
        .map(|p| {
            let (k, v) = p.split_once('=').unwrap_or((p, ""));
            (decode(k), decode(v))
        })
        .collect()
}

fn hex(b: u8) -> Option<u8> {
    (b as char).to_digit(16).map(|d| d as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn encode_decode() {
        let t = "1/2 + w & x=#%^";
        assert_eq!(decode(&encode(t)), t);
        assert_eq!(decode("%zz"), "%zz");
    }
}
