//! The map readers against hand-made maps, and every bad-map class.

use super::*;
use shapeplan_problem::Limits;
use std::path::{Path, PathBuf};

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("shapeplan-nav-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const YAML: &str = "image: room.pgm\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n";

/// A 4 × 3 map: top row occupied at x = 0, middle row unknown at x = 1, the rest free.
fn pgm_p2() -> String {
    "P2\n# a comment\n4 3\n255\n0 254 254 254\n254 128 254 254\n254 254 254 254\n".into()
}

#[test]
fn a_p2_map_reads_with_rows_from_the_bottom() {
    let meta = ros::parse_meta(YAML, "room.yaml").unwrap();
    let img = ros::decode_image(pgm_p2().as_bytes(), "room.pgm").unwrap();
    let g = ros::grid_from(&meta, &img, "room.pgm").unwrap();
    assert_eq!((g.width(), g.height()), (4, 3));
    assert_eq!(g.origin(), [-1.0, 2.0]);
    // Image row 0 is the top: grid row 2.
    assert_eq!(g.at(0, 2), FULL_HEIGHT);
    // 128 is p = 0.498: neither free nor occupied, unknown, an obstacle.
    assert_eq!(g.at(1, 1), FULL_HEIGHT);
    let blocked = (0..3)
        .flat_map(|j| (0..4).map(move |i| (i, j)))
        .filter(|&(i, j)| g.at(i, j) > 0.0)
        .count();
    assert_eq!(blocked, 2);
    // negate: white is occupied.
    let neg = ros::parse_meta(&YAML.replace("negate: 0", "negate: 1"), "room.yaml").unwrap();
    let g = ros::grid_from(&neg, &img, "room.pgm").unwrap();
    assert_eq!(g.at(0, 2), 0.0);
    assert_eq!(g.at(3, 0), FULL_HEIGHT);
}

#[test]
fn p5_16_bit_and_png_read_as_p2() {
    let meta = ros::parse_meta(YAML, "room.yaml").unwrap();
    let p2 = ros::grid_from(
        &meta,
        &ros::decode_image(pgm_p2().as_bytes(), "a").unwrap(),
        "a",
    )
    .unwrap();
    let levels = [0u16, 254, 254, 254, 254, 128, 254, 254, 254, 254, 254, 254];
    let mut p5 = b"P5 4 3 65535\n".to_vec();
    for v in levels {
        p5.extend((u32::from(v) * 257).to_be_bytes()[2..].iter());
    }
    let g5 = ros::grid_from(&meta, &ros::decode_image(&p5, "b").unwrap(), "b").unwrap();
    assert_eq!(g5, p2);
    // PNG, RGBA: channels averaged, alpha ignored.
    let mut png_bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut png_bytes, 4, 3);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc.write_header().unwrap();
        let data: Vec<u8> = levels
            .iter()
            .flat_map(|&v| [v as u8, v as u8, v as u8, 7])
            .collect();
        w.write_image_data(&data).unwrap();
    }
    let gp = ros::grid_from(&meta, &ros::decode_image(&png_bytes, "c").unwrap(), "c").unwrap();
    assert_eq!(gp, p2);
}

#[test]
fn a_ros_map_loads_from_files_with_the_image_beside_it() {
    let d = tmp("load");
    std::fs::write(d.join("room.yaml"), YAML).unwrap();
    std::fs::write(d.join("room.pgm"), pgm_p2()).unwrap();
    let g = ros::load(&d.join("room.yaml"), &Limits::DEFAULT).unwrap();
    assert_eq!(g.at(0, 2), FULL_HEIGHT);
    // A missing image names the YAML file, the field and the path looked for.
    std::fs::remove_file(d.join("room.pgm")).unwrap();
    let e = ros::load(&d.join("room.yaml"), &Limits::DEFAULT).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Read);
    assert_eq!(e.field, "image");
    assert!(
        e.to_string().contains("room.yaml: image: ") && e.reason.contains("does not exist"),
        "{e}"
    );
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn every_bad_yaml_field_is_named() {
    let cases: &[(&str, &str, &str, ErrorKind)] = &[
        ("image: room.pgm\n", "", "image", ErrorKind::Missing),
        ("resolution: 0.5\n", "", "resolution", ErrorKind::Missing),
        (
            "resolution: 0.5\n",
            "resolution: -0.5\n",
            "resolution",
            ErrorKind::Invalid,
        ),
        (
            "resolution: 0.5\n",
            "resolution: .nan\n",
            "resolution",
            ErrorKind::Invalid,
        ),
        (
            "origin: [-1.0, 2.0, 0.0]\n",
            "origin: [1, 2]\n",
            "origin",
            ErrorKind::Invalid,
        ),
        (
            "origin: [-1.0, 2.0, 0.0]\n",
            "origin: [1, 2, 0.5]\n",
            "origin",
            ErrorKind::Invalid,
        ),
        (
            "free_thresh: 0.196\n",
            "free_thresh: 0.7\n",
            "free_thresh",
            ErrorKind::Inconsistent,
        ),
        (
            "occupied_thresh: 0.65\n",
            "occupied_thresh: 1.5\n",
            "occupied_thresh",
            ErrorKind::Invalid,
        ),
        ("negate: 0\n", "negate: 2\n", "negate", ErrorKind::Invalid),
        (
            "negate: 0\n",
            "negate: 0\nmode: scale\n",
            "mode",
            ErrorKind::Invalid,
        ),
        (
            "negate: 0\n",
            "negate: 0\nresolutoin: 1\n",
            "resolutoin",
            ErrorKind::Invalid,
        ),
    ];
    for &(from, to, field, kind) in cases {
        let text = YAML.replace(from, to);
        let e = ros::parse_meta(&text, "m.yaml").unwrap_err();
        assert_eq!(
            (e.field.as_str(), e.kind),
            (field, kind),
            "{from} -> {to}: {e}"
        );
        assert!(
            e.to_string().starts_with(&format!("m.yaml: {field}: ")),
            "{e}"
        );
    }
}

#[test]
fn inconsistent_images_are_refused() {
    let cases: &[(&[u8], &str)] = &[
        (b"P2 4 3 255 0 0 0", "size"),
        (b"P2 4 3 255 0 0 0 0 0 0 0 0 0 0 0 300", "maxval"),
        (b"P5 4 3 255\n\0\0\0", "size"),
        (b"P2 0 3 255\n", "size"),
        (b"P2 4\n", "height"),
        (b"P5 4 3 0\n", "maxval"),
        (b"P5 100000 100000 255\n", "size"),
        (b"GIF89a", "image"),
        (b"\x89PNG\r\n\x1a\nbroken", "image"),
    ];
    for &(bytes, field) in cases {
        let e = ros::decode_image(bytes, "m.pgm").unwrap_err();
        assert_eq!(e.field, field, "{:?}: {e}", String::from_utf8_lossy(bytes));
        assert_eq!(e.file, "m.pgm");
    }
}

fn spec(text: &str) -> MapSpec {
    #[derive(serde::Deserialize)]
    struct Doc {
        map: MapSpec,
    }
    toml::from_str::<Doc>(text).unwrap().map
}

#[test]
fn shapes_mark_every_cell_they_touch_and_heights_are_kept() {
    let m = spec(
        "[map]\nbounds = [[0.0, 0.0], [4.0, 2.0]]\nresolution = 0.1\n\
         circles = [{ center = [1.0, 1.0], radius = 0.3 }]\n\
         boxes = [{ min = [2.0, 0.52], max = [2.02, 1.5], height = 0.75 }]\n\
         polygons = [{ points = [[3.0, 0.2], [3.8, 0.2], [3.4, 1.8]] }]\n",
    );
    let g = m.build("s.toml", Path::new("."), &Limits::DEFAULT).unwrap();
    assert_eq!((g.width(), g.height()), (40, 20));
    // Every point of every shape is in an obstacle cell; cells far from all are free.
    let mut inside = 0;
    for a in 0..400 {
        for b in 0..200 {
            let p = [a as f64 * 0.01 + 0.005, b as f64 * 0.01 + 0.005];
            let (i, j) = g.cell_of(p).unwrap();
            let circle = (p[0] - 1.0).hypot(p[1] - 1.0) <= 0.3;
            let boxed = (2.0..=2.02).contains(&p[0]) && (0.52..=1.5).contains(&p[1]);
            let tri = shapes::inside_polygon(&[[3.0, 0.2], [3.8, 0.2], [3.4, 1.8]], p);
            if circle || tri {
                assert_eq!(g.at(i, j), FULL_HEIGHT, "{p:?}");
                inside += 1;
            }
            if boxed {
                // The thin box (2 cm in a 10 cm grid) is not lost.
                assert!(g.at(i, j) >= 0.75, "{p:?}");
            }
            let far = (p[0] - 1.0).hypot(p[1] - 1.0) > 0.3 + 0.15
                && !(1.85..=2.2).contains(&p[0])
                && p[0] < 2.85;
            if far {
                assert_eq!(g.at(i, j), 0.0, "{p:?}");
            }
        }
    }
    assert!(inside > 1000);
    assert_eq!(g.at(20, 10), 0.75);
    // The low box is an obstacle at its height only.
    let low = Field::new(&g, 0.0);
    let high = Field::new(&g, 1.0);
    assert!(low.clearance([2.3, 1.0]) < 0.3);
    assert!(high.clearance([2.3, 1.0]) > 0.5);
}

#[test]
fn bad_shapes_name_their_field() {
    let base = "[map]\nbounds = [[0.0, 0.0], [4.0, 2.0]]\nresolution = 0.1\n";
    let cases: &[(&str, &str, ErrorKind)] = &[
        (
            "circles = [{ center = [1.0, 1.0], radius = -0.3 }]",
            "map.circles[0].radius",
            ErrorKind::Invalid,
        ),
        (
            "circles = [{ center = [1.0, 1.0], radius = 0.3 }, { center = [1.0, nan], radius = 0.3 }]",
            "map.circles[1].center",
            ErrorKind::Invalid,
        ),
        (
            "boxes = [{ min = [2.0, 1.0], max = [1.0, 2.0] }]",
            "map.boxes[0].max",
            ErrorKind::Inconsistent,
        ),
        (
            "boxes = [{ min = [0.0, 0.0], max = [1.0, 2.0], height = 0.0 }]",
            "map.boxes[0].height",
            ErrorKind::Invalid,
        ),
        (
            "polygons = [{ points = [[0.0, 0.0], [1.0, 0.0]] }]",
            "map.polygons[0].points",
            ErrorKind::Invalid,
        ),
    ];
    for &(line, field, kind) in cases {
        let e = spec(&format!("{base}{line}\n"))
            .build("s.toml", Path::new("."), &Limits::DEFAULT)
            .unwrap_err();
        assert_eq!((e.field.as_str(), e.kind), (field, kind), "{line}: {e}");
        assert!(
            e.to_string().starts_with(&format!("s.toml: {field}: ")),
            "{e}"
        );
    }
    let e = spec("[map]\nresolution = 0.1\n")
        .build("s.toml", Path::new("."), &Limits::DEFAULT)
        .unwrap_err();
    assert_eq!(
        (e.field.as_str(), e.kind),
        ("map.bounds", ErrorKind::Missing)
    );
    let e = spec("[map]\nbounds = [[0.0, 0.0], [0.0, 2.0]]\nresolution = 0.1\n")
        .build("s.toml", Path::new("."), &Limits::DEFAULT)
        .unwrap_err();
    assert_eq!(
        (e.field.as_str(), e.kind),
        ("map.bounds", ErrorKind::Inconsistent)
    );
    let e = spec("[map]\nbounds = [[0.0, 0.0], [1e6, 1e6]]\nresolution = 0.01\n")
        .build("s.toml", Path::new("."), &Limits::DEFAULT)
        .unwrap_err();
    assert!(e.reason.contains("exceeds the cap"), "{e}");
    let e = spec("[map]\nfile = \"room.yaml\"\nresolution = 0.1\n")
        .build("s.toml", Path::new("."), &Limits::DEFAULT)
        .unwrap_err();
    assert_eq!(
        (e.field.as_str(), e.kind),
        ("map.resolution", ErrorKind::Inconsistent)
    );
    assert!(toml::from_str::<toml::Table>("[map]\ncircle = 1").is_ok());
    let unknown = toml::from_str::<MapSpec>("circle = []");
    assert!(
        unknown
            .unwrap_err()
            .to_string()
            .contains("unknown field `circle`")
    );
}

#[test]
fn shapes_lay_onto_a_ros_map() {
    let d = tmp("onto");
    std::fs::write(d.join("room.yaml"), YAML).unwrap();
    std::fs::write(d.join("room.pgm"), pgm_p2()).unwrap();
    let m = spec(
        "[map]\nfile = \"room.yaml\"\ncircles = [{ center = [0.75, 2.25], radius = 0.1, height = 0.5 }]\n",
    );
    let g = m.build("s.toml", &d, &Limits::DEFAULT).unwrap();
    assert_eq!(g.at(3, 0), 0.5);
    assert_eq!(g.at(0, 2), FULL_HEIGHT);
    std::fs::remove_dir_all(&d).unwrap();
}

mod footprints {
    use super::*;
    use nalgebra::SVector;
    use shapeplan_ballbot::Ballbot;
    use shapeplan_ballbot_arms::BallbotArms;
    use shapeplan_core::ShapeAcceleratedSystem;

    #[test]
    fn the_leaning_body_reaches_its_length_times_the_sine_of_the_lean() {
        let sys = Ballbot::default();
        let p = sys.params();
        let look = sys.appearance();
        for deg in [0.0f64, 5.0, 10.0, 20.0] {
            let phi = deg.to_radians();
            // Leaning in pitch (φy) with the ball held at the origin: θy compensates.
            let q = SVector::<f64, 4>::from([-phi, 0.0, 0.0, phi]);
            let f = footprint(&sys, &look, &q);
            assert_eq!(f.len(), 2);
            let ball = f[0];
            assert!((ball.radius - p.r_w).abs() < 1e-12 && ball.a == [0.0, 0.0]);
            assert!(ball.lowest.abs() < 1e-12, "{}", ball.lowest);
            // The body is a rod of twice the CoM height from the ball centre.
            let tip = f[1].a[0].abs().max(f[1].b[0].abs());
            assert!(
                (tip - 2.0 * p.l_b * phi.sin()).abs() < 1e-9,
                "{deg}°: {tip} ({:?})",
                f[1]
            );
            // Across the lean: nothing (to the rounding of the body's frame).
            assert!(
                f[1].a[1].abs() < 1e-6 && f[1].b[1].abs() < 1e-6,
                "{:?}",
                f[1]
            );
        }
    }

    #[test]
    fn an_outstretched_arm_sweeps_its_own_area() {
        let sys = BallbotArms::default();
        let look = sys.appearance();
        let reach = |q: &SVector<f64, 8>| {
            footprint(&sys, &look, q)
                .iter()
                .map(|c| c.reach_from([0.0, 0.0]))
                .fold(0.0, f64::max)
        };
        let rest = reach(&SVector::zeros());
        let mut q = SVector::<f64, 8>::zeros();
        // One arm raised forward to the horizontal.
        q[3] = -std::f64::consts::FRAC_PI_2;
        let raised = reach(&q);
        q[3] = std::f64::consts::FRAC_PI_2;
        let other_way = reach(&q);
        assert!(
            raised.max(other_way) > rest + 0.2,
            "{rest} -> {raised}, {other_way}"
        );
    }

    fn wall_map(height: Option<f64>) -> Map {
        let h = height.map_or(String::new(), |h| format!(", height = {h}"));
        let m = spec(&format!(
            "[map]\nbounds = [[-2.0, -2.0], [2.0, 2.0]]\nresolution = 0.02\n\
             boxes = [{{ min = [0.5, -2.0], max = [0.7, 2.0]{h} }}]\n"
        ));
        Map::new(
            m.build("s.toml", Path::new("."), &Limits::DEFAULT).unwrap(),
            "s.toml",
        )
        .unwrap()
    }

    #[test]
    fn the_ball_clears_a_wall_the_leaning_body_touches() {
        let sys = Ballbot::default();
        let look = sys.appearance();
        let map = wall_map(None);
        let at = |phi: f64| {
            let q = SVector::<f64, 4>::from([-phi, 0.0, 0.0, phi]);
            footprint(&sys, &look, &q)
        };
        let upright = map.footprint_clearance(&at(0.0));
        let ball = map.capsule_clearance(&at(0.0)[0]);
        // The ball is 0.5 m from the wall, less its radius; the bound is within three cells
        // (the raster marks every cell the wall touches, one cell; the field's bound, a cell
        // diagonal; the capsule's sampling, a quarter cell).
        let r = sys.params().r_w;
        assert!(ball <= 0.5 - r && ball > 0.5 - r - 0.06, "{ball}");
        assert!(upright > 0.3, "{upright}");
        let lean = 20f64.to_radians();
        let leaning = at(lean);
        assert!(map.capsule_clearance(&leaning[0]) > 0.33);
        assert!(
            map.footprint_clearance(&leaning) < 0.0,
            "the body's top reaches the wall"
        );
        // A low wall (a step of 3 cm) is under the body (whose rod starts 3.7 cm up, inside
        // the ball): only the ball meets it.
        let low = wall_map(Some(0.03));
        assert!(low.footprint_clearance(&leaning) > 0.33);
        assert!(
            (low.field_for(0.0).clearance([0.3, 0.0]) - map.field().clearance([0.3, 0.0])).abs()
                < 1e-12
        );
        assert!(low.field_for(0.06).clearance([0.3, 0.0]) > 1.0);
    }
}
