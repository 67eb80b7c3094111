//! GLSL source text without a compiler, the one scanner the harness shares: whole-word
//! tokens (the legacy rewriter), comments stripped and declarations found (the importer's
//! uniforms and attributes: statements split at `;`).

/// A uniform a shader declares: its GLSL type, name and array length.
#[derive(Debug, Clone, PartialEq)]
pub struct Uniform {
    pub ty: String,
    pub name: String,
    pub array: Option<u32>,
    /// Declared with an initialiser (`uniform float k = 2.0;`, GLSL 1.20).
    pub initialised: bool,
}

/// The source without comments (lines kept).
pub fn strip_comments(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '/' && chars.peek() == Some(&'/') {
            for d in chars.by_ref() {
                if d == '\n' {
                    out.push('\n');
                    break;
                }
            }
        } else if c == '/' && chars.peek() == Some(&'*') {
            chars.next();
            let mut prev = ' ';
            for d in chars.by_ref() {
                if d == '\n' {
                    out.push('\n');
                }
                if prev == '*' && d == '/' {
                    break;
                }
                prev = d;
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// The uniforms `text` declares (`uniform [precision] type a, b[4];`).
pub fn uniforms(text: &str) -> Vec<Uniform> {
    declarations(text, "uniform")
}

/// The variables `text` declares with `keyword` (`uniform`, `attribute`).
pub fn declarations(text: &str, keyword: &str) -> Vec<Uniform> {
    let mut out = Vec::new();
    let word = format!("{keyword} ");
    for statement in strip_comments(text).split(';') {
        let s = statement.trim();
        // A declaration may follow a preprocessor line or a closing brace in the same chunk.
        let Some(start) = s.rfind(&word).filter(|&i| i == 0 || s[..i].ends_with(['\n', ' ', '}', '{']))
        else {
            continue;
        };
        let mut words = s[start + word.len()..]
            .split_whitespace()
            .filter(|w| !matches!(*w, "lowp" | "mediump" | "highp"));
        let Some(ty) = words.next() else { continue };
        let rest: String = words.collect::<Vec<_>>().join(" ");
        // Declarators split at the commas outside parentheses (an initialiser's are its
        // own), each without its initialiser.
        let mut declarators = vec![String::new()];
        let mut depth = 0i32;
        for c in rest.chars() {
            match c {
                '(' => depth += 1,
                ')' => depth -= 1,
                ',' if depth == 0 => {
                    declarators.push(String::new());
                    continue;
                }
                _ => {}
            }
            declarators.last_mut().expect("one").push(c);
        }
        for declarator in &declarators {
            let initialised = declarator.contains('=');
            let d = declarator.split('=').next().unwrap_or("").trim();
            let (name, array) = match d.split_once('[') {
                // A length the preprocessor gives (`w[N]`) is unknown here: 1 stands for it.
                Some((n, len)) => (n.trim(), Some(len.trim_end_matches(']').trim().parse().unwrap_or(1))),
                None => (d, None),
            };
            if !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                out.push(Uniform { ty: ty.to_owned(), name: name.to_owned(), array, initialised });
            }
        }
    }
    out
}

/// Whether `c` can be part of an identifier.
pub fn is_ident(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// The byte offset of the first whole-token `name` in `text`.
pub fn find_token(text: &str, name: &str) -> Option<usize> {
    let mut from = 0;
    while let Some(k) = text[from..].find(name) {
        let i = from + k;
        let before_ok = text[..i].chars().next_back().is_none_or(|c| !is_ident(c));
        let after_ok = text[i + name.len()..].chars().next().is_none_or(|c| !is_ident(c));
        if before_ok && after_ok {
            return Some(i);
        }
        from = i + name.len();
    }
    None
}

/// Replaces the whole-word occurrences of `from` in `text` by `to`; says whether any was.
pub fn replace_token(text: &str, from: &str, to: &str) -> (String, bool) {
    let mut out = String::with_capacity(text.len());
    let mut found = false;
    let mut rest = text;
    while let Some(i) = find_token(rest, from) {
        out.push_str(&rest[..i]);
        out.push_str(to);
        found = true;
        rest = &rest[i + from.len()..];
    }
    out.push_str(rest);
    (out, found)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_declarations_are_found_with_their_types() {
        let src = "uniform vec3 a, b;\n// uniform float commented;\nuniform mediump float c = 1.0;\n/* uniform int no; */\nuniform sampler2D tex;\nuniform mat4 m[2];\n#define X\nuniform bool flag;";
        let u = uniforms(src);
        let names: Vec<(&str, &str)> = u.iter().map(|u| (u.ty.as_str(), u.name.as_str())).collect();
        assert_eq!(
            names,
            [
                ("vec3", "a"),
                ("vec3", "b"),
                ("float", "c"),
                ("sampler2D", "tex"),
                ("mat4", "m"),
                ("bool", "flag")
            ]
        );
        assert_eq!(u[4].array, Some(2));
    }
}
