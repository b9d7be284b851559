//! The animated view in a real browser: the CLI writes `animation.html`, headless Chromium
//! opens it at `#t=…` and takes screenshots, and the pixels must show the robot where the
//! plan (or the simulation) says, leaning the planned way, with no script error.
//!
//! Chromium is Debian's `chromium` package. When it is missing and the tests run as root on a
//! Debian machine, the first browser test installs it (`apt-get install -y chromium`), so the
//! README's test command passes on a fresh machine; elsewhere they fail, saying how to install
//! it.

use crate::cli::{run, run_ok, scratch};
use serde_json::Value;
use shapeplan_core::ShapeAcceleratedSystem;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};

const W: u32 = 1200;
const H: u32 = 800;

/// The browser: `SHAPEPLAN_CHROMIUM`, or `chromium` on PATH. On a machine without it, the
/// test command installs Debian's package itself when it runs as root with apt-get (README,
/// "The two commands"), once for all tests of the run, so a fresh machine with only the Rust
/// toolchain and python3 passes; anywhere else the tests fail saying how to install it.
pub(crate) fn chromium() -> PathBuf {
    static FOUND: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    match FOUND.get_or_init(find_or_install_chromium) {
        Ok(p) => p.clone(),
        Err(e) => panic!("{e}"),
    }
}

fn find_chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("SHAPEPLAN_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    std::env::var("PATH")
        .unwrap_or_default()
        .split(':')
        .flat_map(|dir| ["chromium", "chromium-browser"].map(|name| Path::new(dir).join(name)))
        .find(|p| p.is_file())
}

fn find_or_install_chromium() -> Result<PathBuf, String> {
    if let Some(p) = find_chromium() {
        return Ok(p);
    }
    let how = "install Debian's package with `apt-get install -y chromium` (as root, the test \
               command does this itself), or set SHAPEPLAN_CHROMIUM to the browser's path";
    // SAFETY: geteuid has no preconditions and cannot fail.
    let root = unsafe { libc::geteuid() } == 0;
    if !root || !Path::new("/usr/bin/apt-get").is_file() {
        return Err(format!(
            "headless Chromium is needed for the animation tests and was not found on PATH: {how}"
        ));
    }
    eprintln!("animation tests: Chromium is missing; installing Debian's package (apt-get)");
    for args in [
        &["update", "-qq"][..],
        &["install", "-y", "-qq", "chromium"][..],
    ] {
        let out = Command::new("/usr/bin/apt-get")
            .args(args)
            .env("DEBIAN_FRONTEND", "noninteractive")
            .output()
            .map_err(|e| format!("apt-get {args:?}: {e}; {how}"))?;
        if !out.status.success() {
            return Err(format!(
                "apt-get {args:?} failed ({}): {}; {how}",
                out.status,
                String::from_utf8_lossy(&out.stderr).trim()
            ));
        }
    }
    find_chromium()
        .ok_or_else(|| format!("apt-get installed chromium, but it is not on PATH; {how}"))
}

/// Runs Chromium headless on `page` at `#t=time` with `what` (`--dump-dom`, and or
/// `--screenshot=FILE`), in a fresh profile, with the flags that keep it off the network.
fn browse(page: &Path, time: f64, what: &[&str], scratch_dir: &Path) -> String {
    browse_in((W, H), page, time, what, scratch_dir)
}

/// [`browse`] in a window of `size` px.
fn browse_in(
    size: (u32, u32),
    page: &Path,
    time: f64,
    what: &[&str],
    scratch_dir: &Path,
) -> String {
    // A fresh profile per launch: the tests launch several browsers at once.
    static LAUNCHES: AtomicUsize = AtomicUsize::new(0);
    let profile = scratch_dir.join(format!(
        "profile-{}",
        LAUNCHES.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::create_dir_all(&profile).unwrap();
    let url = format!("file://{}#t={time}", page.canonicalize().unwrap().display());
    let out = Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            "--force-device-scale-factor=1",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--window-size={},{}", size.0, size.1))
        .args(what)
        .arg(&url)
        .output()
        .expect("chromium runs");
    assert!(
        out.status.success(),
        "chromium {what:?} {url}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let _ = std::fs::remove_dir_all(&profile);
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The page's `<body>` attributes after load: its status and the side view's map (dumped by
/// the launch that takes the screenshot, so both see one layout).
struct Dom {
    status: String,
    /// Page pixels of world (x, z): px = ox + s·x, py = oy − s·z.
    s: f64,
    ox: f64,
    /// The side view's rectangle, page pixels: left, top, width, height.
    rect: [f64; 4],
}

fn attribute(dom: &str, name: &str) -> String {
    let key = format!("{name}=\"");
    let start = dom
        .find(&key)
        .unwrap_or_else(|| panic!("no {name} in the DOM:\n{dom:.2000}"));
    let rest = &dom[start + key.len()..];
    rest[..rest.find('"').unwrap()].to_string()
}

fn numbers(s: &str) -> Vec<f64> {
    s.split(',').map(|x| x.parse().unwrap()).collect()
}

fn parse_dom(text: &str) -> Dom {
    let side = numbers(&attribute(text, "data-side"));
    let rect = numbers(&attribute(text, "data-side-rect"));
    Dom {
        status: attribute(text, "data-status"),
        s: side[0],
        ox: side[1],
        rect: [rect[0], rect[1], rect[2], rect[3]],
    }
}

/// The screenshot's RGB pixels.
fn read_png(file: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(file).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let rgb: Vec<u8> = buf[..info.buffer_size()]
        .chunks(channels)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    (info.width, info.height, rgb)
}

/// `f` on every item, each on its own thread, results in order. A browser launch mostly waits
/// (on its own start-up and on the page), so the launches of one test overlap.
fn par_map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    std::thread::scope(|scope| {
        let f = &f;
        let runs: Vec<_> = items.iter().map(|x| scope.spawn(move || f(x))).collect();
        runs.into_iter().map(|r| r.join().unwrap()).collect()
    })
}

/// The page at `#t=time`: its DOM attributes and its screenshot, from one browser launch.
fn view(page: &Path, time: f64, dir: &Path) -> (Dom, (u32, u32, Vec<u8>)) {
    let file = dir.join(format!("shot-{time}.png"));
    let shot = format!("--screenshot={}", file.display());
    let text = browse(page, time, &["--dump-dom", &shot], dir);
    (parse_dom(&text), read_png(&file))
}

/// Mean column of the pixels of colour `rgb` (within 40 per channel) inside `rect`.
fn centroid_x(shot: &(u32, u32, Vec<u8>), rect: [f64; 4], rgb: [u8; 3]) -> Option<f64> {
    let (w, h, px) = shot;
    let (mut sum, mut count) = (0.0, 0usize);
    let (x0, y0) = (rect[0].max(0.0) as u32, rect[1].max(0.0) as u32);
    let (x1, y1) = (
        ((rect[0] + rect[2]) as u32).min(*w),
        ((rect[1] + rect[3]) as u32).min(*h),
    );
    for y in y0..y1 {
        for x in x0..x1 {
            let i = 3 * (y * w + x) as usize;
            if (0..3).all(|c| (px[i + c] as i32 - rgb[c] as i32).abs() <= 40) {
                sum += x as f64 + 0.5;
                count += 1;
            }
        }
    }
    (count >= 4).then(|| sum / count as f64)
}

const CYAN: [u8; 3] = [0, 255, 255];
const MAGENTA: [u8; 3] = [255, 0, 255];

fn column(doc: &Value, key: &str, k: usize, i: usize) -> f64 {
    doc["samples"][key][k][i].as_f64().unwrap()
}

#[test]
fn the_ballbot_is_drawn_where_the_plan_puts_it_leaning_the_planned_way() {
    let dir = scratch("animation", "plan");
    run_ok(&["plan", "--out", dir.to_str().unwrap(), "--animate"]);
    let page = dir.join("animation.html");
    let plan: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("plan.json")).unwrap()).unwrap();
    let t: Vec<f64> = plan["samples"]["t"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let l_b = shapeplan_ballbot::Ballbot::default().params().l_b;
    let mut leaned = 0;
    let times = [0.5, 1.5, 2.5, 3.5, 4.5];
    let views = par_map(&times, |&time| view(&page, time, &dir));
    for (time, (d, shot)) in times.into_iter().zip(views) {
        let k = t
            .iter()
            .position(|x| (x - time).abs() < 1e-9)
            .expect("a sample time");
        assert_eq!(d.status, "ok", "t = {time}: the page logged a script error");
        // The ball's centre is the planned world position (the ground reference).
        let x = column(&plan, "world", k, 0);
        let ball = centroid_x(&shot, d.rect, CYAN).expect("the ball's centre is drawn");
        let want = d.ox + d.s * x;
        assert!(
            (ball - want).abs() <= 3.0,
            "t = {time}: ball at {ball} px, plan says {want} px"
        );
        // The body's top is 2 ℓ_b up the body, turned by the planned lean φ_y (q_s = [φx, φy]).
        let phi_y = column(&plan, "qs", k, 1);
        let top = centroid_x(&shot, d.rect, MAGENTA).expect("the body's top is drawn");
        let want_top = d.ox + d.s * (x + 2.0 * l_b * phi_y.sin());
        assert!(
            (top - want_top).abs() <= 3.0,
            "t = {time}: body top at {top} px, plan says {want_top} px (φy = {phi_y})"
        );
        if (want_top - want).abs() > 4.0 {
            assert_eq!(
                (top - ball).signum(),
                phi_y.signum(),
                "t = {time}: lean drawn the wrong way"
            );
            leaned += 1;
        }
    }
    assert!(
        leaned >= 2,
        "the plan leans visibly at {leaned} of the times"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_simulation_shows_the_simulated_ball_and_its_signals() {
    let dir = scratch("animation", "sim");
    run_ok(&[
        "simulate",
        "--scenario",
        "body-line",
        "--out",
        dir.to_str().unwrap(),
        "--animate",
        "--push",
        "0,20,1,0.5",
    ]);
    let page = dir.join("animation.html");
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("\"kind\":\"simulation\"") && html.contains("\"comp\":[{"));
    let csv = std::fs::read_to_string(dir.join("signals.csv")).unwrap();
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let xi = head.iter().position(|h| *h == "x_sim").unwrap();
    let times = [1.2, 2.0];
    let views = par_map(&times, |&time| view(&page, time, &dir));
    for (time, (d, shot)) in times.into_iter().zip(views) {
        let row: Vec<f64> = csv
            .lines()
            .skip(1)
            .map(|l| {
                l.split(',')
                    .map(|v| v.parse().unwrap())
                    .collect::<Vec<f64>>()
            })
            .find(|r| (r[0] - time).abs() < 1e-9)
            .expect("a logged tick");
        assert_eq!(d.status, "ok");
        let ball = centroid_x(&shot, d.rect, CYAN).expect("the ball is drawn");
        let want = d.ox + d.s * row[xi];
        assert!(
            (ball - want).abs() <= 3.0,
            "t = {time}: ball at {ball} px, simulation says {want} px"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn every_system_is_drawn_without_script_errors() {
    let dir = scratch("animation", "systems");
    let names = shapeplan_problem::registry::names();
    par_map(&names, |name| {
        let out_dir = dir.join(name);
        let out = run(&[
            "plan",
            "--system",
            name,
            "--out",
            out_dir.to_str().unwrap(),
            "--animate",
        ]);
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let page = out_dir.join("animation.html");
        let (d, shot) = view(&page, 1.0, &out_dir);
        assert_eq!(d.status, "ok", "{name}: the page logged a script error");
        assert!(
            centroid_x(&shot, d.rect, CYAN).is_some(),
            "{name}: no ground reference drawn"
        );
        assert!(
            centroid_x(&shot, d.rect, MAGENTA).is_some(),
            "{name}: no body drawn"
        );
    });
    let _ = std::fs::remove_dir_all(&dir);
}

/// A navigation opened with `shapeplan animate`: the page draws every obstacle of the
/// map.json beside the plan where the map has it. Each drawn rectangle, read back from the
/// page (`data-obstacles`, page pixels), is the map's rectangle through the top view's map
/// (`data-top`: px = ox + s·x, py = oy − s·y), and the screenshot's pixel at its centre has
/// the obstacle's grey, on a 2D map (the furnished room) and a line map (the door).
#[test]
fn a_navigation_page_draws_the_obstacles_where_the_map_has_them() {
    let dir = scratch("animation", "navigation");
    par_map(&["room", "door"], |name| {
        let out_dir = dir.join(name);
        let map = format!("examples/maps/{name}.toml");
        let out = run(&["navigate", &map, "--out", out_dir.to_str().unwrap()]);
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let out = run(&["animate", out_dir.to_str().unwrap()]);
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let doc: Value =
            serde_json::from_str(&std::fs::read_to_string(out_dir.join("map.json")).unwrap())
                .unwrap();
        let want = doc["obstacles"].as_array().unwrap();
        assert!(!want.is_empty(), "{name}");
        let page = out_dir.join("animation.html");
        let file = out_dir.join("shot.png");
        let shot_arg = format!("--screenshot={}", file.display());
        // A window tall enough that the top view's layout follows its width alone, so the
        // DOM's (dumped in a shorter viewport) and the screenshot's agree.
        let dom = browse_in(
            (1200, 1100),
            &page,
            1.0,
            &["--dump-dom", &shot_arg],
            &out_dir,
        );
        let (w, _, px) = read_png(&file);
        assert_eq!(
            attribute(&dom, "data-status"),
            "ok",
            "{name}: a script error"
        );
        let top = numbers(&attribute(&dom, "data-top"));
        let (s, ox, oy) = (top[0], top[1], top[2]);
        assert!(s > 10.0, "{name}: {s} px per m");
        let drawn: Vec<Vec<f64>> = attribute(&dom, "data-obstacles")
            .split(';')
            .map(numbers)
            .collect();
        assert_eq!(drawn.len(), want.len(), "{name}: every obstacle drawn once");
        let mut sampled = 0;
        for (k, (o, r)) in want.iter().zip(&drawn).enumerate() {
            let at = |c: &str, a: usize| o[c][a].as_f64().unwrap();
            let expect = [
                ox + s * at("min", 0),
                oy - s * at("max", 1),
                ox + s * at("max", 0),
                oy - s * at("min", 1),
            ];
            for a in 0..4 {
                assert!(
                    (r[a] - expect[a]).abs() <= 0.02,
                    "{name}: obstacle {k} drawn at {r:?} px, the map has it at {expect:?} px"
                );
            }
            // Its pixels: the centre of a rectangle of a few pixels is grey (the obstacles'
            // shades, from 0x4d to 0xc8), not the page's white or a path's colour.
            if r[2] - r[0] >= 4.0 && r[3] - r[1] >= 4.0 {
                let (x, y) = (((r[0] + r[2]) / 2.0) as u32, ((r[1] + r[3]) / 2.0) as u32);
                let i = 3 * (y * w + x) as usize;
                let c = [px[i], px[i + 1], px[i + 2]];
                let grey = c[0].abs_diff(c[1]) <= 3 && c[1].abs_diff(c[2]) <= 3;
                assert!(
                    grey && (0x40..=0xd0).contains(&c[0]),
                    "{name}: obstacle {k}'s centre ({x}, {y}) px is {c:?}"
                );
                sampled += 1;
            }
        }
        assert!(
            sampled >= want.len().min(2),
            "{name}: {sampled} obstacles sampled"
        );
    });
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_script_error_is_seen_by_the_test() {
    // The check above can fail: a page whose data is cut off reports the error in its DOM.
    let dir = scratch("animation", "broken");
    let out = run(&[
        "plan",
        "--system",
        "cart-pole",
        "--out",
        dir.to_str().unwrap(),
        "--animate",
    ]);
    assert!(out.status.success());
    let page = dir.join("animation.html");
    let html = std::fs::read_to_string(&page).unwrap();
    let broken = html.replacen("\"shapes\":[", "\"shapes\":[}", 1);
    assert_ne!(html, broken);
    std::fs::write(&page, broken).unwrap();
    let text = browse(&page, 0.5, &["--dump-dom"], &dir);
    assert_eq!(attribute(&text, "data-status"), "error", "{text:.500}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `shapeplan animate` on a broken copy of a good output: exit 1, one `error:` line naming
/// the file and the field, no panic, and no HTML written.
fn refuses(args: &[&str], dir: &Path, says: &[&str]) {
    let out = run(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.is_empty()).collect();
    assert_eq!(lines.len(), 1, "{args:?}: one error line, got:\n{err}");
    assert!(lines[0].starts_with("error: "), "{err}");
    for s in says {
        assert!(
            lines[0].contains(s),
            "{args:?}: `{}` does not say `{s}`",
            lines[0]
        );
    }
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        !dir.join("animation.html").exists(),
        "{args:?}: HTML written"
    );
}

/// A navigation's map.json that is not one, or whose obstacle is malformed, is one error line
/// naming the file and the field, and no page.
#[test]
fn a_bad_map_beside_a_plan_is_one_line_error_and_no_html() {
    let dir = scratch("animation", "bad-map");
    let good = dir.join("good");
    run_ok(&[
        "navigate",
        "examples/maps/door.toml",
        "--out",
        good.to_str().unwrap(),
    ]);
    let plan = std::fs::read_to_string(good.join("plan.json")).unwrap();
    let map = std::fs::read_to_string(good.join("map.json")).unwrap();
    let cases = [
        (
            "truncated",
            map[..map.len() / 2].to_string(),
            vec!["map.json: JSON: "],
        ),
        (
            "reversed",
            map.replacen("\"min\"", "\"tmp\"", 1)
                .replacen("\"max\"", "\"min\"", 1)
                .replacen("\"tmp\"", "\"max\"", 1),
            vec![
                "map.json: obstacles[0].max: ",
                "must be above and right of min",
            ],
        ),
        (
            "height",
            map.replacen("\"height\": null", "\"height\": -1.0", 1),
            vec!["map.json: obstacles[0].height: -1 must be a finite height"],
        ),
    ];
    for (name, text, says) in cases {
        let case = dir.join(name);
        std::fs::create_dir_all(&case).unwrap();
        std::fs::write(case.join("plan.json"), &plan).unwrap();
        std::fs::write(case.join("map.json"), text).unwrap();
        refuses(&["animate", case.to_str().unwrap()], &case, &says);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_plan_and_signal_files_are_one_line_errors_and_no_html() {
    let dir = scratch("animation", "bad");
    let good = dir.join("good");
    let sim = dir.join("sim");
    assert!(
        run(&[
            "plan",
            "--system",
            "cart-pole",
            "--out",
            good.to_str().unwrap()
        ])
        .status
        .success()
    );
    assert!(
        run(&[
            "simulate",
            "--scenario",
            "body-line",
            "--out",
            sim.to_str().unwrap()
        ])
        .status
        .success()
    );
    let plan_json = std::fs::read_to_string(good.join("plan.json")).unwrap();
    let plan_csv = std::fs::read_to_string(good.join("plan.csv")).unwrap();
    let signals = std::fs::read_to_string(sim.join("signals.csv")).unwrap();
    let summary = std::fs::read_to_string(sim.join("summary.json")).unwrap();
    // A case: files to write into a fresh folder, the file to animate, extra flags, and what
    // the error must name.
    type Case<'a> = (
        &'a str,
        Vec<(&'a str, String)>,
        &'a str,
        Vec<&'a str>,
        Vec<&'a str>,
    );
    let cases: Vec<Case> = vec![
        (
            "missing folder content",
            vec![],
            ".",
            vec![],
            vec!["folder", "holds no plan.json"],
        ),
        (
            "missing file",
            vec![],
            "plan.json",
            vec![],
            vec!["plan.json: file: does not exist"],
        ),
        (
            "truncated plan.json",
            vec![("plan.json", plan_json[..plan_json.len() / 2].to_string())],
            "plan.json",
            vec![],
            vec!["plan.json: JSON:", "truncated"],
        ),
        (
            "non-finite plan.json",
            vec![(
                "plan.json",
                plan_json.replacen(
                    "\"qs\": [\n      [\n        0.0",
                    "\"qs\": [\n      [\n        \"NaN\"",
                    1,
                ),
            )],
            "plan.json",
            vec![],
            // The typed reader (shapeplan_report::doc::PlanDoc): serde names line and column.
            vec!["plan.json: JSON: invalid type: string \"NaN\", expected f64 at line"],
        ),
        (
            "plan.json of another system",
            vec![("plan.json", plan_json.clone())],
            "plan.json",
            vec!["--system", "ballbot"],
            vec!["plan.json: system: the file is of system `cart-pole`, not `ballbot`"],
        ),
        (
            "plan.json claiming another system",
            vec![(
                "plan.json",
                plan_json
                    .replacen("\"system\": \"cart-pole\"", "\"system\": \"ballbot\"", 1)
                    .replacen("\"preset\": \"default\"", "\"preset\": \"ijrr2014\"", 1),
            )],
            "plan.json",
            vec![],
            vec!["plan.json: samples.qx: row 0 has 1 values, but the system needs 2"],
        ),
        (
            "truncated plan.csv",
            vec![("plan.csv", plan_csv[..plan_csv.len() - 7].to_string())],
            "plan.csv",
            vec!["--system", "cart-pole"],
            vec!["plan.csv: end:", "truncated"],
        ),
        (
            "non-finite plan.csv",
            vec![("plan.csv", {
                let mut lines: Vec<String> = plan_csv.lines().map(String::from).collect();
                let mut f: Vec<String> = lines[3].split(',').map(String::from).collect();
                f[2] = "inf".into();
                lines[3] = f.join(",");
                lines.join("\n") + "\n"
            })],
            "plan.csv",
            vec!["--system", "cart-pole"],
            vec![
                "plan.csv: line 4, column world_x:",
                "`inf` is not a finite number",
            ],
        ),
        (
            "plan.csv of another system",
            vec![("plan.csv", plan_csv.clone())],
            "plan.csv",
            vec!["--system", "ballbot"],
            vec!["plan.csv: column", "missing (a file of another system?)"],
        ),
        (
            "plan.csv naming no system",
            vec![("plan.csv", plan_csv.clone())],
            "plan.csv",
            vec![],
            vec!["plan.csv: system: the file does not name its system"],
        ),
        (
            "signals.csv of another system",
            vec![
                ("signals.csv", signals.clone()),
                (
                    "summary.json",
                    summary.replacen("\"system\": \"ballbot\"", "\"system\": \"ballbot-arms\"", 1),
                ),
            ],
            "signals.csv",
            vec![],
            vec!["signals.csv: column alpha_lx: missing"],
        ),
        (
            "truncated signals.csv",
            vec![
                ("signals.csv", signals[..signals.len() / 3].to_string()),
                ("summary.json", summary.clone()),
            ],
            "signals.csv",
            vec![],
            vec!["signals.csv: end: the last line is cut off"],
        ),
        (
            "non-finite signals.csv",
            vec![
                (
                    "signals.csv",
                    signals.replacen("\n0.000000e0,", "\nNaN,", 1),
                ),
                ("summary.json", summary.clone()),
            ],
            "signals.csv",
            vec![],
            vec!["signals.csv: line 2, column t: `NaN` is not a finite number"],
        ),
    ];
    for (i, (what, files, target, flags, says)) in cases.into_iter().enumerate() {
        let case = dir.join(format!("case{i}"));
        std::fs::create_dir_all(&case).unwrap();
        for (name, text) in &files {
            std::fs::write(case.join(name), text).unwrap();
        }
        let path = case.join(target);
        let mut args = vec!["animate", path.to_str().unwrap()];
        args.extend(flags);
        eprintln!("case: {what}");
        refuses(&args, &case, &says);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The size cap: a 10 s motion (body-bezier, Eq. 37, plus the 2 s tail) simulated with
/// mismatch and sensor noise, every 500 Hz tick in the page, stays under 2 MB.
#[test]
fn a_ten_second_simulation_at_its_logged_rate_is_under_two_megabytes() {
    let dir = scratch("animation", "size");
    run_ok(&[
        "simulate",
        "--scenario",
        "body-bezier",
        "--mismatch",
        "mass=0.1,com=0.1",
        "--noise",
        "0.05,0.5",
        "--seed",
        "1",
        "--out",
        dir.to_str().unwrap(),
        "--animate",
    ]);
    let html = std::fs::read_to_string(dir.join("animation.html")).unwrap();
    let ticks = std::fs::read_to_string(dir.join("signals.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    assert!(ticks >= 5000, "{ticks} ticks");
    // Every tick is in the page: the time channel has one entry per tick.
    assert_eq!(shapeplan_view::html::samples_in(&html), Some(ticks));
    assert!(html.len() <= 2_000_000, "{} bytes", html.len());
    let _ = std::fs::remove_dir_all(&dir);
}
