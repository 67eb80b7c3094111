//! `relieflab bench --quick`: it runs, writes what it says, and its error figures are the
//! same from one run to the next (only the timings may differ).

mod common;

use relieflab::bench::{self, Options, Row};

fn errors(rows: &[Row]) -> Vec<String> {
    rows.iter()
        .map(|r| {
            format!(
                "{} {} {} {:?} {:?} {:.9} {:?}",
                r.technique,
                r.view,
                r.material,
                r.hit.map(|h| (h.mean, h.p95, h.over_one)),
                r.fetches,
                r.flip,
                r.time_ms > 0.0
            )
        })
        .collect()
}

#[test]
fn the_quick_bench_is_repeatable_and_ranks_by_measurement() {
    let out = common::scratch("bench");
    let options = Options { quick: true, out: out.clone(), techniques: Vec::new() };
    let (first, table) = bench::run(&options).unwrap();
    let (second, _) = bench::run(&options).unwrap();
    assert_eq!(errors(&first), errors(&second), "error figures differ between two runs");
    for name in ["bench.csv", "table1.md", "chart.png", "error_relief_80.png", "truth_45.png"] {
        assert!(out.join(name).is_file(), "{name} missing");
    }
    let chart = image::open(out.join("chart.png")).unwrap().to_rgba8();
    let (_, spread) = relieflab::picture::luminance_stats(&chart, 0, chart.width());
    assert!(spread > 5.0, "the chart looks blank");
    let csv = std::fs::read_to_string(out.join("bench.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + first.len());
    // Every technique of the catalog is in the table, with the thesis's row where it has one.
    for id in ["texture", "bump", "parallax", "parallax_limited", "steep_parallax", "pom", "relief"] {
        assert!(first.iter().any(|r| r.technique == id), "{id} not benched");
    }
    assert!(table.contains("| Relief mapping (§6.1.2) | yes | 2 | no | 4 | yes |"), "{table}");
    // What the measurements must show: relief far nearer the truth than parallax at 80°.
    let mean_at = |id: &str, view: f32| {
        let v: Vec<f64> = first
            .iter()
            .filter(|r| r.technique == id && r.view == view)
            .filter_map(|r| r.hit.map(|h| h.mean))
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    assert!(mean_at("relief", 45.0) < 0.5, "relief at 45°: {}", mean_at("relief", 45.0));
    assert!(mean_at("parallax", 80.0) > 10.0 * mean_at("relief", 80.0));
    let texture: Vec<_> = first.iter().filter(|r| r.technique == "texture").collect();
    assert!(!texture.is_empty(), "the bench measured no texture mapping");
    assert!(texture.iter().all(|r| r.hit.is_none()));
}

#[test]
fn the_scale_bench_shows_the_linear_searches_and_the_hierarchy_apart() {
    // `bench scale --quick`: emblem at 64², 128², 256², plane at 80°. The linear search's
    // fetches do not grow with the field while its error does; the maximum mipmap's error
    // stays below relief 64 + 8's at every size while its fetches grow by about as much as
    // log2 N (×1.33 here), far less than N (×4).
    let (rows, table) = relieflab::bench::scale::run("emblem", true).unwrap();
    eprintln!("{table}");
    let of = |label: &str| -> Vec<&relieflab::bench::scale::ScaleRow> {
        rows.iter().filter(|r| r.label == label).collect()
    };
    for label in ["relief 11+5", "relief 64+8", "relaxed_cone 15+6", "max_mip", "qdm"] {
        assert_eq!(of(label).len(), 3, "{label}");
        assert!(table.contains(&format!("| {label} |")), "{label} not in the table");
    }
    let relief = of("relief 11+5");
    assert!((relief[2].fetches / relief[0].fetches - 1.0).abs() < 0.05, "relief's fetches changed");
    assert!(relief[2].hit_error > 2.0 * relief[0].hit_error, "relief's error did not grow with N");
    let (mip, fine) = (of("max_mip"), of("relief 64+8"));
    for (m, f) in mip.iter().zip(&fine) {
        assert!(
            m.hit_error <= f.hit_error,
            "{}²: max_mip {} vs relief 64+8 {}",
            m.size,
            m.hit_error,
            f.hit_error
        );
        assert!(m.fetches * 4.0 <= f.fetches, "{}²: max_mip {} fetches vs {}", m.size, m.fetches, f.fetches);
    }
    let growth = mip[2].fetches / mip[0].fetches;
    assert!(growth > 1.0 && growth < 2.0, "max_mip's fetches grew ×{growth}");
}
