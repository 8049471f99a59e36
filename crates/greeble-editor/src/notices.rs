//! What the editor tells the artist in words: one typed channel for every
//! message (a refused edit, a file that would not open, "deleted cube-3").
//! A notice is shown in the status bar until the document changes after it
//! was posted, so a message from an earlier edit never lingers over later
//! work; errors are also logged.

/// How a notice reads: information, something to look at, or a failure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    Info,
    Warning,
    Error,
}

/// One message for the artist.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Notice {
    pub level: Level,
    pub text: String,
    /// The document revision it was posted at.
    revision: u64,
}

/// The current notice, if any.
#[derive(Clone, Debug, Default)]
pub struct Notices {
    current: Option<Notice>,
}

impl Notices {
    /// Posts a notice at document revision `revision`, replacing the last.
    pub fn post(&mut self, level: Level, text: impl Into<String>, revision: u64) {
        let text = text.into();
        match level {
            Level::Error => log::warn!("{text}"),
            Level::Warning | Level::Info => log::info!("{text}"),
        }
        self.current = Some(Notice { level, text, revision });
    }

    /// The notice to show while the document is at `revision`.
    pub fn current(&self, revision: u64) -> Option<&Notice> {
        self.current.as_ref().filter(|n| n.revision == revision)
    }

    pub fn dismiss(&mut self) {
        self.current = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_notice_lasts_until_the_document_changes() {
        let mut notices = Notices::default();
        notices.post(Level::Error, "refused: a cycle", 4);
        assert_eq!(notices.current(4).map(|n| n.text.as_str()), Some("refused: a cycle"));
        assert!(notices.current(5).is_none(), "the next edit clears it");
    }
}
