//! Share links: a whole document in a URL fragment, with no server involved.
//!
//! The payload after `#` is `g<version>.` followed by the document's compact
//! JSON, deflated (miniz_oxide) and base64url-encoded without padding. The
//! link version (`g1`) names this encoding; the document inside carries its
//! own format version, so a link from a newer Greeble is refused with the
//! same message as a newer file. Links are bounded both ways: at most
//! [`MAX_LINK_CHARS`] characters, and at most [`MAX_LINK_DOCUMENT_BYTES`]
//! once inflated (a small link cannot expand into gigabytes).

use base64::Engine;
use base64::engine::general_purpose::URL_SAFE_NO_PAD;

use crate::document::Document;
use crate::json::LoadError;

/// The prefix of this encoding's payloads.
pub const LINK_PREFIX: &str = "g1.";
/// Longer links are refused (browsers and chat tools cut URLs around here).
pub const MAX_LINK_CHARS: usize = 64 * 1024;
/// A link may inflate to at most this much JSON.
pub const MAX_LINK_DOCUMENT_BYTES: usize = 4 * 1024 * 1024;

/// Why a document cannot be shared as a link, or a link cannot be opened.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ShareError {
    #[error("this document makes a link of {} KB, more than the {} KB a link may hold; save it as a file to share it", .chars / 1024, MAX_LINK_CHARS / 1024)]
    DocumentTooLarge { chars: usize },
    #[error("the link is too long ({} KB; at most {} KB)", .chars / 1024, MAX_LINK_CHARS / 1024)]
    LinkTooLong { chars: usize },
    #[error("the link was made by a newer Greeble (link version {0}); update Greeble to open it")]
    NewerLink(String),
    #[error("the link does not hold a Greeble document")]
    NotALink,
    #[error("the link is damaged (not base64url: {0})")]
    NotBase64(String),
    #[error("the link's document is larger than {} MB", MAX_LINK_DOCUMENT_BYTES / (1024 * 1024))]
    InflatesTooFar,
    #[error("the link is damaged or cut short (its data does not inflate)")]
    Damaged,
    #[error("the link is damaged (not UTF-8 text)")]
    NotText,
    #[error("the link's document cannot be opened: {0}")]
    Document(#[from] LoadError),
}

/// The URL fragment (without `#`) that holds `doc`, or why it cannot be shared.
pub fn encode(doc: &Document) -> Result<String, ShareError> {
    let json = doc.to_compact_json();
    let deflated = miniz_oxide::deflate::compress_to_vec(json.as_bytes(), 9);
    let link = format!("{LINK_PREFIX}{}", URL_SAFE_NO_PAD.encode(deflated));
    if link.len() > MAX_LINK_CHARS {
        return Err(ShareError::DocumentTooLarge { chars: link.len() });
    }
    Ok(link)
}

/// The document in a URL fragment (with or without the leading `#`).
pub fn decode(fragment: &str) -> Result<Document, ShareError> {
    let payload = fragment.strip_prefix('#').unwrap_or(fragment).trim();
    if payload.len() > MAX_LINK_CHARS {
        return Err(ShareError::LinkTooLong { chars: payload.len() });
    }
    let Some(data) = payload.strip_prefix(LINK_PREFIX) else {
        return match payload.split_once('.') {
            Some((version, _)) if version.starts_with('g') && version[1..].parse::<u32>().is_ok() => {
                Err(ShareError::NewerLink(version[1..].to_owned()))
            }
            _ => Err(ShareError::NotALink),
        };
    };
    let deflated = URL_SAFE_NO_PAD.decode(data).map_err(|e| ShareError::NotBase64(e.to_string()))?;
    let json =
        miniz_oxide::inflate::decompress_to_vec_with_limit(&deflated, MAX_LINK_DOCUMENT_BYTES).map_err(|e| match e
            .status
        {
            miniz_oxide::inflate::TINFLStatus::HasMoreOutput => ShareError::InflatesTooFar,
            _ => ShareError::Damaged,
        })?;
    let text = std::str::from_utf8(&json).map_err(|_| ShareError::NotText)?;
    Ok(Document::from_json(text)?)
}
