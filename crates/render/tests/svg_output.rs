//! The SVG figures are well-formed XML with the elements tests and readers rely on.

use gatebot_render::{TrajectoryFigure, svg};

use crate::{WORLDS, builtin, episode, handcoded, short_history};

fn parse(text: &str) -> roxmltree::Document<'_> {
    roxmltree::Document::parse(text).unwrap_or_else(|e| panic!("not well-formed XML: {e}"))
}

fn count(doc: &roxmltree::Document<'_>, tag: &str, class: &str) -> usize {
    doc.descendants()
        .filter(|n| n.has_tag_name(tag) && n.attribute("class") == Some(class))
        .count()
}

#[test]
fn trajectory_svg_has_one_polygon_per_obstacle_and_64_restarts() {
    let c = handcoded();
    for name in WORLDS {
        let task = builtin(name);
        let t = episode(&task, &c);
        let text = gatebot_render::trajectory_svg(&task, &t, "handcoded");
        let doc = parse(&text);
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "svg");
        assert_eq!(
            root.tag_name().namespace(),
            Some("http://www.w3.org/2000/svg")
        );
        assert_eq!(
            count(&doc, "polygon", "obstacle"),
            task.world().obstacles.len(),
            "{name}"
        );
        assert_eq!(count(&doc, "circle", "restart"), 64, "{name}");
        assert_eq!(count(&doc, "text", "restart-label"), 64, "{name}");
        assert_eq!(count(&doc, "circle", "target"), 1, "{name}");
        assert_eq!(count(&doc, "circle", "start"), 1, "{name}");
        let legs = t.steps.last().map_or(0, |s| s.leg as usize + 1);
        assert_eq!(
            count(&doc, "polyline", "path"),
            legs,
            "{name}: a path per leg"
        );
        let texts: Vec<&str> = doc.descendants().filter_map(|n| n.text()).collect();
        assert!(texts.contains(&name), "{name}: the legend names the world");
        assert!(texts.contains(&"handcoded"));
    }
}

#[test]
fn svg_size_matches_the_figure() {
    let task = builtin("convex");
    let t = episode(&task, &handcoded());
    let figure = TrajectoryFigure::new(&task, &t, "handcoded");
    let text = svg(&figure);
    let doc = parse(&text);
    let (w, h) = gatebot_render::Figure::size(&figure);
    let attr = |k| {
        doc.root_element()
            .attribute(k)
            .unwrap()
            .parse::<f64>()
            .unwrap()
    };
    assert!((attr("width") - w).abs() < 0.01 && (attr("height") - h).abs() < 0.01);
}

#[test]
fn map_and_table_svgs_parse_with_all_cells_and_a_legend() {
    let c = handcoded();
    let map = gatebot_render::map_svg(c.table());
    let doc = parse(&map);
    assert_eq!(count(&doc, "polygon", "cell"), 48);
    assert_eq!(count(&doc, "polygon", "legend-swatch"), 8);
    assert_eq!(count(&doc, "polyline", "glyph"), 48 + 8);
    for m in gatebot_core::sim::robot::Motion::ALL {
        let name = format!("{} {}", m as u8, m.name());
        assert!(map.contains(&name), "the legend names {name}");
    }
    let table = gatebot_render::table_svg(c.table(), None);
    let doc = parse(&table);
    assert_eq!(count(&doc, "polygon", "cell"), 256);
    assert_eq!(count(&doc, "polygon", "legend-swatch"), 8);
}

#[test]
fn evolution_svg_parses_with_three_curves() {
    let history = short_history(3);
    assert_eq!(history.len(), 3);
    let text = gatebot_render::evolution_svg(&history);
    let doc = parse(&text);
    for class in ["best-fitness", "mean-fitness", "best-steps"] {
        let line = doc
            .descendants()
            .find(|n| n.has_tag_name("polyline") && n.attribute("class") == Some(class))
            .unwrap_or_else(|| panic!("no {class} curve"));
        assert_eq!(line.attribute("points").unwrap().split(' ').count(), 3);
    }
    assert!(text.contains("fitness (reaches + Φ)"));
    assert!(text.contains("robot steps (motions)"));
    assert!(!text.contains("normalised"));
    // generations.csv read back draws the same picture
    let csv = {
        let mut s = String::from(gatebot_core::learn::evolve::GenerationStats::CSV_HEADER);
        for h in &history {
            s.push('\n');
            s.push_str(&h.csv_line());
        }
        s
    };
    let back = gatebot_render::parse_generations_csv(&csv).unwrap();
    assert_eq!(gatebot_render::evolution_svg(&back), text);
}

#[test]
fn an_empty_history_still_draws() {
    let doc_text = gatebot_render::evolution_svg(&[]);
    let doc = parse(&doc_text);
    assert!(
        doc.descendants()
            .any(|n| n.text() == Some("no generations yet"))
    );
}
