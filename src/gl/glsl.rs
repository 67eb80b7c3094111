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

/// The variables `text` declares with `keyword` (`uniform`, `attribute`). An array's length
/// may be a macro or a constant expression (`w[MAX_LIGHTS]`, `w[N * 2]`): it is worked out
/// from the `#define`s and `const int`s of `text`; one that cannot be is 1.
pub fn declarations(text: &str, keyword: &str) -> Vec<Uniform> {
    let mut out = Vec::new();
    let stripped = strip_comments(text);
    let constants = constants(&stripped);
    for statement in stripped.split(';') {
        let s = statement.trim();
        // A declaration may follow a preprocessor line or a closing brace in the same chunk;
        // the keyword is a whole word followed by any white space.
        let Some(start) = last_keyword(s, keyword) else { continue };
        let mut words = s[start + keyword.len()..]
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
                Some((n, len)) => {
                    let len = evaluate(len.trim_end().trim_end_matches(']'), &constants, 0);
                    (n.trim(), Some(len.and_then(|v| u32::try_from(v).ok()).filter(|v| *v > 0).unwrap_or(1)))
                }
                None => (d, None),
            };
            if !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                out.push(Uniform { ty: ty.to_owned(), name: name.to_owned(), array, initialised });
            }
        }
    }
    out
}

/// Where the last whole-word `keyword` followed by white space starts in `s`, at the start
/// of the statement or after white space or a brace.
fn last_keyword(s: &str, keyword: &str) -> Option<usize> {
    let mut found = None;
    let mut from = 0;
    while let Some(k) = s[from..].find(keyword) {
        let i = from + k;
        let before = s[..i].chars().next_back();
        let after = s[i + keyword.len()..].chars().next();
        if before.is_none_or(|c| c.is_whitespace() || c == '}' || c == '{')
            && after.is_some_and(char::is_whitespace)
        {
            found = Some(i);
        }
        from = i + keyword.len();
    }
    found
}

/// The integer macros (`#define N 4`, `#define N (M * 2)`) and constants (`const int N = 3;`)
/// of `text`, by name, unevaluated.
fn constants(text: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for line in text.lines() {
        let t = line.trim_start();
        if let Some(rest) = t.strip_prefix('#').map(str::trim_start).and_then(|r| r.strip_prefix("define")) {
            let rest = rest.trim_start();
            let name: String = rest.chars().take_while(|c| is_ident(*c)).collect();
            // A function-like macro is not a constant.
            if !name.is_empty() && !rest[name.len()..].starts_with('(') {
                out.push((name.clone(), rest[name.len()..].trim().to_owned()));
            }
        }
    }
    for statement in text.split(';') {
        let s = statement.trim();
        let Some(i) = last_keyword(s, "const") else { continue };
        let rest = s[i + "const".len()..].trim_start();
        let Some(rest) = rest.strip_prefix("int").filter(|r| r.starts_with(char::is_whitespace)) else {
            continue;
        };
        if let Some((name, value)) = rest.split_once('=') {
            out.push((name.trim().to_owned(), value.trim().to_owned()));
        }
    }
    out
}

/// An integer constant expression (numbers, names of `constants`, + − * / %, parentheses),
/// or None when it is not one (`depth` bounds macros that name each other).
fn evaluate(expr: &str, constants: &[(String, String)], depth: u32) -> Option<i64> {
    if depth > 16 {
        return None;
    }
    let mut tokens = Vec::new();
    let mut chars = expr.chars().peekable();
    while let Some(&c) = chars.peek() {
        if c.is_whitespace() {
            chars.next();
        } else if is_ident(c) {
            let mut word = String::new();
            while let Some(&d) = chars.peek().filter(|d| is_ident(**d)) {
                word.push(d);
                chars.next();
            }
            let value = match word.trim_end_matches(['u', 'U']).parse::<i64>() {
                Ok(v) => v,
                Err(_) => {
                    let (_, body) = constants.iter().rev().find(|(n, _)| *n == word)?;
                    evaluate(body, constants, depth + 1)?
                }
            };
            tokens.push(Token::Number(value));
        } else if "+-*/%()".contains(c) {
            tokens.push(Token::Op(c));
            chars.next();
        } else {
            return None;
        }
    }
    let mut at = 0;
    let value = sum(&tokens, &mut at)?;
    (at == tokens.len()).then_some(value)
}

#[derive(Clone, Copy)]
enum Token {
    Number(i64),
    Op(char),
}

fn sum(t: &[Token], at: &mut usize) -> Option<i64> {
    let mut v = product(t, at)?;
    while let Some(Token::Op(op @ ('+' | '-'))) = t.get(*at).copied() {
        *at += 1;
        let r = product(t, at)?;
        v = if op == '+' { v.checked_add(r)? } else { v.checked_sub(r)? };
    }
    Some(v)
}

fn product(t: &[Token], at: &mut usize) -> Option<i64> {
    let mut v = unary(t, at)?;
    while let Some(Token::Op(op @ ('*' | '/' | '%'))) = t.get(*at).copied() {
        *at += 1;
        let r = unary(t, at)?;
        v = match op {
            '*' => v.checked_mul(r)?,
            '/' => v.checked_div(r)?,
            _ => v.checked_rem(r)?,
        };
    }
    Some(v)
}

fn unary(t: &[Token], at: &mut usize) -> Option<i64> {
    match t.get(*at).copied()? {
        Token::Number(v) => {
            *at += 1;
            Some(v)
        }
        Token::Op('-') => {
            *at += 1;
            unary(t, at)?.checked_neg()
        }
        Token::Op('(') => {
            *at += 1;
            let v = sum(t, at)?;
            matches!(t.get(*at), Some(Token::Op(')'))).then(|| *at += 1)?;
            Some(v)
        }
        _ => None,
    }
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

    #[test]
    fn array_lengths_are_worked_out_from_macros_and_constants() {
        let src = "#define MAX 4\n#define TWICE (MAX * 2)\n#define F(x) x\nconst int N = 3;\n\
                   uniform\tfloat a[MAX];\nuniform vec4 b[TWICE - 1], c[N*2+1];\nuniform float d[UNKNOWN];\n\
                   uniform float e[F(2)];\nuniform float f[1 / 0];";
        let lengths: Vec<(String, Option<u32>)> =
            uniforms(src).into_iter().map(|u| (u.name, u.array)).collect();
        let want = [("a", 4), ("b", 7), ("c", 7), ("d", 1), ("e", 1), ("f", 1)];
        assert_eq!(lengths, want.map(|(n, l)| (n.to_owned(), Some(l))));
    }
}
