//! The figure and the obstacles' file (crate::figure) against the map and the plan they draw.

use crate::figure::{FOOTPRINTS, blocks, footprints, map_json, svg};
use crate::*;
use std::path::Path;

fn room() -> (NavFile, Map) {
    let text = "[map]\nbounds = [[0.0, 0.0], [6.0, 4.0]]\nresolution = 0.05\n\
                boxes = [{ min = [2.8, 0.0], max = [3.2, 3.0] }, { min = [4.0, 3.0], max = [5.0, 3.5], height = 0.7 }]\n\
                circles = [{ center = [1.5, 3.0], radius = 0.3, height = 0.4 }]\n\
                [navigation]\nstart = [1.0, 1.0]\ngoal = [5.0, 1.0]\n";
    let nav = file::parse(text, "f.toml").unwrap();
    let map = nav
        .map
        .map(
            "f.toml",
            Path::new("."),
            &shapeplan_problem::Limits::DEFAULT,
        )
        .unwrap();
    (nav, map)
}

#[test]
fn the_blocks_cover_every_obstacle_cell_once_at_its_height() {
    let (_, map) = room();
    let g = map.grid();
    let bs = blocks(g);
    // Fewer rectangles than obstacle cells: rows merged (the wall is one rectangle).
    let cells = g.heights().iter().filter(|h| **h > 0.0).count();
    assert!(
        bs.len() < cells / 10,
        "{} blocks for {cells} cells",
        bs.len()
    );
    let mut seen = vec![0u8; g.width() * g.height()];
    let r = g.resolution();
    for b in &bs {
        let i0 = ((b.min[0] - g.origin()[0]) / r).round() as usize;
        let i1 = ((b.max[0] - g.origin()[0]) / r).round() as usize;
        let j0 = ((b.min[1] - g.origin()[1]) / r).round() as usize;
        let j1 = ((b.max[1] - g.origin()[1]) / r).round() as usize;
        assert!(i1 > i0 && j1 > j0, "{b:?}");
        for j in j0..j1 {
            for i in i0..i1 {
                assert_eq!(g.at(i, j), b.height, "{b:?} at cell {i}, {j}");
                seen[j * g.width() + i] += 1;
            }
        }
    }
    for (k, h) in g.heights().iter().enumerate() {
        assert_eq!(seen[k], u8::from(*h > 0.0), "cell {k}");
    }
    // map.json: the same rectangles, full height as null.
    let doc = map_json(&map);
    let obstacles = doc["obstacles"].as_array().unwrap();
    assert_eq!(obstacles.len(), bs.len());
    for (o, b) in obstacles.iter().zip(&bs) {
        assert_eq!(o["min"][0].as_f64().unwrap(), b.min[0]);
        assert_eq!(o["max"][1].as_f64().unwrap(), b.max[1]);
        assert_eq!(
            o["height"].as_f64(),
            b.height.is_finite().then_some(f64::from(b.height))
        );
    }
    assert_eq!(doc["line"], false);
}

#[test]
fn the_figure_draws_the_obstacles_the_paths_and_the_footprints() {
    let (nav, map) = room();
    let n = navigate(
        &shapeplan_problem::Problem::default(),
        &map,
        &nav.navigation,
        "f.toml",
    )
    .unwrap();
    let text = svg(&n, &map).unwrap();
    assert!(text.starts_with("<svg") && text.ends_with("</svg>\n"));
    let bs = blocks(map.grid());
    // The background, then one rectangle per block, shaded by height: full height darkest.
    assert_eq!(text.matches("<rect").count(), 1 + bs.len());
    let g = map.grid();
    let px = shapeplan_report::svg::Svg::new([g.origin(), g.upper()], figure::WIDTH, figure::PAD);
    let fill = |h: f32| {
        let b = bs.iter().find(|b| b.height == h).unwrap();
        let ([x, _], [_, y]) = (px.px(b.min), px.px(b.max));
        let at = text
            .find(&format!("<rect x=\"{x:.2}\" y=\"{y:.2}\""))
            .unwrap();
        text[at..].split("fill=\"#").nth(1).unwrap()[..2].to_string()
    };
    let (full, tall, low) = (fill(f32::INFINITY), fill(0.7), fill(0.4));
    assert!(full < tall && tall < low, "{full} {tall} {low}");
    // Two paths (desired dashed, planned solid) and the map's edge.
    assert_eq!(text.matches("<polyline").count(), 3);
    assert_eq!(text.matches("stroke-dasharray").count(), 1);
    // Every capsule of the footprint at each of the instants.
    let prints = footprints(&n.planned, FOOTPRINTS).unwrap();
    assert_eq!(prints.len(), FOOTPRINTS);
    assert_eq!(prints[0].0, 0.0);
    assert_eq!(prints[FOOTPRINTS - 1].0, *n.planned.plan.t.last().unwrap());
    let caps: usize = prints.iter().map(|(_, c)| c.len()).sum();
    let drawn =
        text.matches("stroke=\"#ff7f0e\"").count() + text.matches("fill=\"#ff7f0e\"").count();
    assert_eq!(drawn, caps);
    // The first footprint is the robot at rest at the start: its ball under the start.
    let ball = prints[0].1[0];
    assert!(
        (ball.a[0] - 1.0).abs() < 1e-9 && (ball.a[1] - 1.0).abs() < 1e-9,
        "{ball:?}"
    );
    // The same run gives the same text.
    assert_eq!(svg(&n, &map).unwrap(), text);
    // The files: the figure and the obstacles before the summary, which stays last.
    let names: Vec<String> = files::with_map(&n, &map)
        .unwrap()
        .into_iter()
        .map(|f| f.name)
        .collect();
    assert_eq!(
        &names[names.len() - 3..],
        ["map.svg", "map.json", "navigation.json"]
    );
    for name in &names {
        assert!(files::names().contains(&name.as_str()), "{name}");
    }
}
