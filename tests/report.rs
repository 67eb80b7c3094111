//! `relieflab report`: the lesson page, generated in full (quick settings) and read back as a
//! browser would need it: every technique named, an equation (MathML) for each technique
//! the equations file gives one, every image decoding, every internal link resolving, no
//! remote resource, and a size a course site can host. (CI also opens it in headless
//! Chromium: `.ci/report_check.py`.)

mod common;

use std::collections::HashSet;

use base64::Engine;

#[test]
fn the_report_is_one_self_contained_page_that_names_every_technique() {
    let dir = common::scratch("report");
    let page = dir.join("report.html");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_relieflab"))
        .args(["report", "--quick", "-o"])
        .arg(&page)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.len() < 20_000_000, "the page is {} bytes", html.len());
    assert!(!html.contains("http://") && !html.contains("https://"), "the page refers to the network");
    assert!(!html.contains("<script"), "the page needs no script");
    // Every technique of the catalog has its article.
    let catalog = relieflab::effect::catalog::catalog(&common::root().join("glsl")).unwrap();
    for e in &catalog.effects {
        assert!(
            html.contains(&format!("<article class=\"technique\" id=\"{}\">", e.id)),
            "no page for {}",
            e.id
        );
    }
    // An equation, as MathML, in each technique's article that the equations file gives one.
    let equations = std::fs::read_to_string(common::root().join("docs/lesson/equations.toml")).unwrap();
    let with: HashSet<&str> =
        equations.lines().filter_map(|l| l.strip_prefix("technique = \"")?.strip_suffix('"')).collect();
    for id in &with {
        let start = html.find(&format!("id=\"{id}\">")).unwrap_or_else(|| panic!("no article {id}"));
        let end = html[start..].find("</article>").map(|k| start + k).unwrap();
        assert!(html[start..end].contains("<math"), "{id}'s page has no rendered equation");
    }
    // Every image is a PNG that decodes.
    let mut images = 0;
    for part in html.split("src=\"data:image/png;base64,").skip(1) {
        let data = &part[..part.find('"').unwrap()];
        let bytes = base64::engine::general_purpose::STANDARD.decode(data).unwrap();
        let img = image::load_from_memory(&bytes).unwrap();
        assert!(img.width() > 0 && img.height() > 0);
        images += 1;
    }
    assert!(images >= catalog.effects.len() * 6, "only {images} images");
    assert!(!html.contains("src=\"http") && !html.contains("src=\"file"), "an image is not embedded");
    // Every internal link resolves to an id on the page.
    let ids: HashSet<&str> = html.split(" id=\"").skip(1).map(|p| &p[..p.find('"').unwrap()]).collect();
    for part in html.split("href=\"#").skip(1) {
        let target = &part[..part.find('"').unwrap()];
        assert!(ids.contains(target), "a link to #{target}, which is no anchor");
    }
    // The glossary has the thesis's own terms.
    assert!(html.contains("reljefno preslikavanje") && html.contains("id=\"glossary\""));
}
