//! Shareable links: a whole parameter set in a URL fragment,
//! `#p=<base64url of the preset's compact RON>`, so a link opens the same
//! case in the browser build. Decoding goes through the same validation as
//! a preset file, so a tampered link is caught with the same messages.
//!
//! Pure: no I/O. The web entry point reads and writes `location.hash`.

use crate::preset::{Preset, PresetError, RawPreset};
use thiserror::Error;

/// The fragment key of a shared parameter set.
pub const KEY: &str = "p=";

/// Why a link could not be opened.
#[derive(Debug, Error, PartialEq)]
pub enum ShareError {
    #[error("the link has no parameters (expected '#p=…')")]
    NoParameters,
    #[error("the link's parameters are not valid base64url: {0}")]
    Encoding(String),
    #[error("the link's parameters are not text: {0}")]
    Text(String),
    #[error("the link's parameters are not a valid preset: {0}")]
    Preset(#[from] PresetError),
}

/// The fragment (without `#`) for a raw preset.
pub fn encode(raw: &RawPreset) -> String {
    let ron = ron::to_string(raw).expect("a RawPreset always serialises to RON");
    format!("{KEY}{}", base64url_encode(ron.as_bytes()))
}

/// The preset in a fragment (with or without the leading `#`). An empty
/// fragment is [`ShareError::NoParameters`].
pub fn decode(fragment: &str) -> Result<Preset, ShareError> {
    let f = fragment.strip_prefix('#').unwrap_or(fragment);
    let data = f
        .split('&')
        .find_map(|part| part.strip_prefix(KEY))
        .ok_or(ShareError::NoParameters)?;
    let bytes = base64url_decode(data).map_err(ShareError::Encoding)?;
    let text = String::from_utf8(bytes).map_err(|e| ShareError::Text(e.to_string()))?;
    Ok(crate::preset::parse_preset(&text)?)
}

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";

/// RFC 4648 §5 base64url without padding.
fn base64url_encode(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        let chars = chunk.len() + 1;
        for i in 0..chars {
            let idx = (n >> (18 - 6 * i)) & 63;
            out.push(ALPHABET[idx as usize] as char);
        }
    }
    out
}

/// Inverse of [`base64url_encode`]; also accepts `=` padding and the
/// standard alphabet's `+` and `/` (links pasted through other tools).
fn base64url_decode(text: &str) -> Result<Vec<u8>, String> {
    let text = text.trim_end_matches('=');
    let mut out = Vec::with_capacity(text.len() * 3 / 4);
    let mut acc: u32 = 0;
    let mut bits = 0;
    for (pos, c) in text.bytes().enumerate() {
        let v = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'-' | b'+' => 62,
            b'_' | b'/' => 63,
            _ => return Err(format!("character {:?} at {pos}", c as char)),
        };
        acc = (acc << 6) | u32::from(v);
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    if bits >= 6 {
        return Err("truncated data".to_string());
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preset::{builtin, load_builtin};

    #[test]
    fn base64url_matches_rfc_4648_vectors() {
        let cases: &[(&str, &str)] = &[
            ("", ""),
            ("f", "Zg"),
            ("fo", "Zm8"),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg"),
            ("fooba", "Zm9vYmE"),
            ("foobar", "Zm9vYmFy"),
        ];
        for (plain, coded) in cases {
            assert_eq!(base64url_encode(plain.as_bytes()), *coded);
            assert_eq!(base64url_decode(coded).unwrap(), plain.as_bytes());
        }
        assert_eq!(base64url_encode(&[0xfb, 0xff]), "-_8");
        assert_eq!(base64url_decode("+/8=").unwrap(), vec![0xfb, 0xff]);
    }

    #[test]
    fn every_builtin_round_trips_through_a_link() {
        for b in builtin() {
            let p = b.load().unwrap();
            let link = encode(&p.to_raw());
            assert!(link.starts_with("p="));
            assert!(
                link.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "=-_".contains(c)),
                "URL-safe"
            );
            let back = decode(&format!("#{link}")).unwrap();
            assert_eq!(back.params, p.params, "{}", b.id);
            assert_eq!(back.name, p.name);
        }
    }

    #[test]
    fn bad_links_say_why() {
        let mut raw = load_builtin("model_bulldozer").unwrap().to_raw();
        raw.vehicle.weight_n = -5.0;
        let tampered = encode(&raw);
        let cases: Vec<(String, &str)> = vec![
            ("".into(), "no parameters"),
            ("#x=1".into(), "no parameters"),
            ("#p=a*b".into(), "not valid base64url"),
            ("#p=A".into(), "truncated"),
            (
                format!("#p={}", base64url_encode(&[0xff, 0xfe])),
                "not text",
            ),
            (
                format!("#p={}", base64url_encode(b"(name: 1")),
                "not a valid preset",
            ),
            (format!("#{tampered}"), "vehicle.weight_n = -5"),
        ];
        for (link, want) in cases {
            let err = decode(&link).unwrap_err().to_string();
            assert!(err.contains(want), "{link}: {err}");
        }
    }
}
