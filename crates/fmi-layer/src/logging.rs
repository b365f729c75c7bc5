//! Log categories and the message escaping the FMI logger expects.

/// The log categories declared in `<LogCategories>`, with their descriptions.
pub const CATEGORIES: [(&str, &str); 5] = [
    (
        "logStatusWarning",
        "Messages returned with status fmi2Warning",
    ),
    (
        "logStatusDiscard",
        "Messages returned with status fmi2Discard",
    ),
    ("logStatusError", "Messages returned with status fmi2Error"),
    ("logStatusFatal", "Messages returned with status fmi2Fatal"),
    (
        "logCalls",
        "Every call of an FMI function with its arguments",
    ),
];

/// A log category (index into [`CATEGORIES`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// `logStatusWarning`
    Warning = 0,
    /// `logStatusDiscard`
    Discard = 1,
    /// `logStatusError`
    Error = 2,
    /// `logStatusFatal`
    Fatal = 3,
    /// `logCalls`
    Calls = 4,
}

impl Category {
    /// The category name as declared in the model description.
    pub fn name(self) -> &'static str {
        CATEGORIES[self as usize].0
    }

    /// The category with the given name.
    pub fn from_name(name: &str) -> Option<Category> {
        [
            Self::Warning,
            Self::Discard,
            Self::Error,
            Self::Fatal,
            Self::Calls,
        ]
        .into_iter()
        .find(|c| c.name() == name)
    }
}

/// Escape a message for the FMI logger: the message is a printf-style format string in which
/// `#<type><vr>#` refers to a variable, so a literal `#` becomes `##` and `%` becomes `%%`.
/// NUL characters, which cannot cross the C boundary, become `\0`.
pub fn escape(message: &str) -> String {
    let mut out = String::with_capacity(message.len() + 8);
    for ch in message.chars() {
        match ch {
            '#' => out.push_str("##"),
            '%' => out.push_str("%%"),
            '\0' => out.push_str("\\0"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping() {
        assert_eq!(escape("a #r12# 5% b\0"), "a ##r12## 5%% b\\0");
    }

    #[test]
    fn names_roundtrip() {
        for (name, _) in CATEGORIES {
            assert_eq!(Category::from_name(name).unwrap().name(), name);
        }
        assert_eq!(Category::from_name("nope"), None);
    }
}
