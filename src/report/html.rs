//! The report's pieces of HTML: pictures as data URIs, equations as MathML, GLSL with its
//! syntax classes and equation links, Markdown tables, the pipeline as SVG.

use std::collections::HashMap;
use std::sync::OnceLock;

use anyhow::Result;
use base64::Engine;
use image::RgbaImage;
use syntect::parsing::{ParseState, Scope, ScopeStack, SyntaxSet};
use syntect::util::LinesWithEndings;

/// `&`, `<`, `>`, `"` escaped.
pub(crate) fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// A PNG as a `data:` URI, so the page holds its images.
pub(crate) fn data_uri(image: &RgbaImage) -> Result<String> {
    let bytes = crate::files::png_bytes(
        image.as_raw(),
        image.width(),
        image.height(),
        image::ExtendedColorType::Rgba8,
    )?;
    Ok(format!("data:image/png;base64,{}", base64::engine::general_purpose::STANDARD.encode(bytes)))
}

/// LaTeX as a MathML `<math display="block">` element (rendered when the report is
/// written: the reader needs no script).
pub(crate) fn math(latex: &str) -> String {
    let storage = pulldown_latex::Storage::new();
    let parser = pulldown_latex::Parser::new(latex, &storage);
    let config = pulldown_latex::RenderConfig {
        display_mode: pulldown_latex::config::DisplayMode::Block,
        ..Default::default()
    };
    let mut out = String::new();
    match pulldown_latex::push_mathml(&mut out, parser, config) {
        Ok(()) => out,
        Err(e) => format!("<pre class=\"latex-error\">{}: {}</pre>", escape(latex), escape(&e.to_string())),
    }
}

/// The GLSL grammar (two-face's, for syntect).
fn syntaxes() -> &'static SyntaxSet {
    static SET: OnceLock<SyntaxSet> = OnceLock::new();
    SET.get_or_init(two_face::syntax::extra_newlines)
}

/// The classes of a scope: `comment.line.glsl` → `hl-comment hl-line hl-glsl`.
fn classes(scope: Scope) -> String {
    scope.build_string().split('.').map(|p| format!("hl-{p}")).collect::<Vec<_>>().join(" ")
}

/// A shader as numbered lines, each one balanced HTML (the spans open at its start are
/// those of the line before), with syntax classes; a line citing "eq. N" for an equation
/// the page shows links to it. `prefix` makes the lines' ids unique on the page.
pub(crate) fn highlight(text: &str, prefix: &str, anchors: &HashMap<String, String>) -> String {
    let set = syntaxes();
    let syntax = set.find_syntax_by_name("GLSL").unwrap_or_else(|| set.find_syntax_plain_text());
    let mut state = ParseState::new(syntax);
    let mut stack = ScopeStack::new();
    let mut out = String::from("<pre class=\"code\">");
    for (k, line) in LinesWithEndings::from(text).enumerate() {
        let open: String =
            stack.as_slice().iter().map(|s| format!("<span class=\"{}\">", classes(*s))).collect();
        let before = stack.len() as isize;
        let body = match state.parse_line(line, set) {
            Ok(ops) => match syntect::html::line_tokens_to_classed_spans(
                line,
                &ops,
                syntect::html::ClassStyle::SpacedPrefixed { prefix: "hl-" },
                &mut stack,
            ) {
                Ok((html, delta)) => {
                    let close = "</span>".repeat((before + delta).max(0) as usize);
                    // The line's own newline (inside a comment's span, maybe): lines are blocks.
                    format!("{open}{}{close}", html.replace('\n', ""))
                }
                Err(_) => escape(line.trim_end()),
            },
            Err(_) => escape(line.trim_end()),
        };
        let n = k + 1;
        let cites: Vec<String> = cited(line)
            .into_iter()
            .filter_map(|label| {
                anchors.get(&label).map(|a| format!("<a class=\"eqref\" href=\"#{a}\">eq. {label}</a>"))
            })
            .collect();
        out.push_str(&format!(
            "<span class=\"ln\" id=\"{prefix}-{n}\"><span class=\"no\">{n:>3}</span> {body}{}</span>",
            if cites.is_empty() {
                String::new()
            } else {
                format!(" <span class=\"cites\">{}</span>", cites.join(" "))
            }
        ));
    }
    out.push_str("</pre>");
    out
}

/// The equation numbers a line cites: "eq. 4.2.1.5", "(eq. 5.2.1)", "eqs. 4.1.1-4.1.2".
fn cited(line: &str) -> Vec<String> {
    let mut labels = Vec::new();
    let mut rest = line;
    while let Some(i) = rest.find("eq") {
        rest = &rest[i + 2..];
        let after = rest.trim_start_matches('s').trim_start_matches('.').trim_start();
        let number: String = after.chars().take_while(|c| c.is_ascii_digit() || *c == '.').collect();
        let number = number.trim_end_matches('.');
        if number.contains('.') {
            labels.push(number.to_owned());
            // A range "4.1.1-4.1.2": the second too.
            let tail = &after[number.len()..];
            if let Some(second) = tail.strip_prefix('-').or_else(|| tail.strip_prefix('–')) {
                let n: String = second.chars().take_while(|c| c.is_ascii_digit() || *c == '.').collect();
                let n = n.trim_end_matches('.');
                if n.contains('.') {
                    labels.push(n.to_owned());
                }
            }
        }
    }
    labels.dedup();
    labels
}

/// Markdown as the bench writes it (paragraphs, pipe tables, `code`, **bold**) to HTML.
pub(crate) fn markdown_to_html(markdown: &str) -> String {
    let inline = |text: &str| -> String {
        let mut out = String::new();
        for (k, part) in escape(text).split('`').enumerate() {
            if k % 2 == 1 {
                out.push_str(&format!("<code>{part}</code>"));
            } else {
                let mut bold = false;
                for (j, piece) in part.split("**").enumerate() {
                    if j > 0 {
                        out.push_str(if bold { "</strong>" } else { "<strong>" });
                        bold = !bold;
                    }
                    out.push_str(piece);
                }
                if bold {
                    out.push_str("</strong>");
                }
            }
        }
        out
    };
    let cells = |line: &str| -> Vec<String> {
        line.trim().trim_matches('|').split('|').map(|c| c.trim().to_owned()).collect()
    };
    let mut out = String::new();
    let lines: Vec<&str> = markdown.lines().collect();
    let mut k = 0;
    while k < lines.len() {
        let line = lines[k];
        if line.trim_start().starts_with('|') {
            out.push_str("<div class=\"table\"><table>");
            let header = cells(line);
            out.push_str("<thead><tr>");
            for h in &header {
                out.push_str(&format!("<th>{}</th>", inline(h)));
            }
            out.push_str("</tr></thead><tbody>");
            k += 1;
            if k < lines.len() && lines[k].contains("---") {
                k += 1;
            }
            while k < lines.len() && lines[k].trim_start().starts_with('|') {
                out.push_str("<tr>");
                for c in cells(lines[k]) {
                    out.push_str(&format!("<td>{}</td>", inline(&c)));
                }
                out.push_str("</tr>");
                k += 1;
            }
            out.push_str("</tbody></table></div>");
            continue;
        }
        if !line.trim().is_empty() {
            out.push_str(&format!("<p>{}</p>", inline(line.trim())));
        }
        k += 1;
    }
    out
}

/// The programmable pipeline of §7.1 as an SVG: the application's attributes and uniforms
/// into the vertex program, varyings through rasterisation into the fragment program, the
/// colour into the frame.
pub(crate) fn pipeline_svg() -> String {
    let boxes = [
        ("application", "attributes, uniforms", "#e8eef8"),
        ("vertex program", "gl_Position, varyings", "#dff0e0"),
        ("rasterisation", "varyings interpolated", "#f2f2f2"),
        ("fragment program", "gl_FragColor (gl_FragDepth)", "#f8e6d8"),
        ("frame buffer", "depth test, blending", "#eeeeee"),
    ];
    let (w, h, gap) = (170, 78, 36);
    let width = boxes.len() as i32 * (w + gap) - gap + 20;
    // Inline SVG needs no namespace in HTML (the parser knows it by its tag).
    let mut svg = format!(
        "<svg class=\"pipeline\" viewBox=\"0 0 {width} 120\" role=\"img\" aria-label=\"the programmable pipeline\">"
    );
    svg.push_str("<defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"7\" markerHeight=\"7\" orient=\"auto\"><path d=\"M0,0 L10,5 L0,10 z\" fill=\"#444\"/></marker></defs>");
    for (k, (title, sub, fill)) in boxes.iter().enumerate() {
        let x = 10 + k as i32 * (w + gap);
        svg.push_str(&format!(
            "<rect x=\"{x}\" y=\"20\" width=\"{w}\" height=\"{h}\" rx=\"8\" fill=\"{fill}\" stroke=\"#555\"/>\
             <text x=\"{}\" y=\"52\" text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\">{}</text>\
             <text x=\"{}\" y=\"74\" text-anchor=\"middle\" font-size=\"11\">{}</text>",
            x + w / 2,
            escape(title),
            x + w / 2,
            escape(sub)
        ));
        if k + 1 < boxes.len() {
            let x1 = x + w;
            svg.push_str(&format!(
                "<line x1=\"{x1}\" y1=\"59\" x2=\"{}\" y2=\"59\" stroke=\"#444\" stroke-width=\"2\" marker-end=\"url(#arrow)\"/>",
                x1 + gap - 2
            ));
        }
    }
    svg.push_str("</svg>");
    svg
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_cites_its_equations() {
        assert_eq!(cited("// Phong, eq. 4.2.1.5, the same"), vec!["4.2.1.5"]);
        assert_eq!(cited("vec2 uv = t + h * v.xy / v.z; // (eq. 5.2.1)."), vec!["5.2.1"]);
        assert_eq!(cited("// the normal map (eqs. 4.1.1-4.1.2)"), vec!["4.1.1", "4.1.2"]);
        assert!(cited("// equals nothing, eq. 7").is_empty());
    }

    #[test]
    fn highlighted_lines_are_balanced_and_link_to_equations() {
        let anchors: HashMap<String, String> =
            [("5.2.1".to_owned(), "eq-5-2-1".to_owned())].into_iter().collect();
        let text = "/* a comment\n   over lines */\nuniform float s; // eq. 5.2.1\n";
        let html = highlight(text, "p", &anchors);
        let inner = html.trim_start_matches("<pre class=\"code\">").trim_end_matches("</pre>");
        let lines: Vec<&str> = inner.split("<span class=\"ln\"").skip(1).collect();
        assert_eq!(lines.len(), 3, "{html}");
        for line in lines {
            // Each line's own spans open and close within it (the "ln" span's opening tag
            // was the split).
            assert_eq!(line.matches("<span").count() + 1, line.matches("</span>").count(), "{line}");
            assert!(!line.contains('\n'), "{line}");
        }
        assert!(html.contains("href=\"#eq-5-2-1\""));
        assert!(html.contains("hl-comment"));
    }

    #[test]
    fn latex_becomes_mathml_and_markdown_tables_become_tables() {
        let m = math("T_n = T_v + h' \\frac{V_{x,y}}{V_z}");
        assert!(m.starts_with("<math") && m.contains("<mfrac>"), "{m}");
        let t = markdown_to_html("Table.\n\n| a | b |\n| --- | --- |\n| `x` | **y** |\n");
        assert!(
            t.contains("<p>Table.</p>")
                && t.contains("<td><code>x</code></td>")
                && t.contains("<strong>y</strong>")
        );
    }
}
