//! Text from outside as it may be shown on a terminal.

use std::borrow::Cow;

/// `text` safe to print on a terminal: every control character but the newline and the tab
/// written as an escape (`\u{1b}`), so that a file name, a workspace's effect name or a
/// shader's log cannot move the cursor, clear the screen, retitle the window or hide a line
/// behind a carriage return. Text without one is returned as it is.
pub fn shown(text: &str) -> Cow<'_, str> {
    let unsafe_char = |c: char| c.is_control() && c != '\n' && c != '\t';
    if !text.chars().any(unsafe_char) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if unsafe_char(c) {
            out.extend(c.escape_unicode());
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

#[cfg(test)]
mod tests {
    use super::shown;

    #[test]
    fn control_characters_are_escaped_and_the_rest_kept() {
        assert_eq!(shown("plain name.png: not an image"), "plain name.png: not an image");
        assert!(matches!(shown("a\tb\nc"), std::borrow::Cow::Borrowed(_)));
        assert_eq!(shown("evil\u{1b}[2J\u{1b}]0;title\u{7}.png"), "evil\\u{1b}[2J\\u{1b}]0;title\\u{7}.png");
        assert_eq!(shown("ok\rhidden"), "ok\\u{d}hidden");
        assert_eq!(shown("\u{9b}31m č ✓"), "\\u{9b}31m č ✓");
    }
}
