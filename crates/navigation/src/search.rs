//! The route search: A* over the grid's cell centres, 8-connected, on the cells and edges
//! whose clearance holds for a disc of the footprint's radius at rest plus the margin (the
//! inflation), then shortened by string pulling (a leg is kept when it holds the same
//! clearance: an any-angle route, as Theta* gives, from the A* route; docs/navigation.md).
//!
//! Clearance along a segment is checked on samples at most half a cell apart: a sample of
//! clearance bound `c ≥ inflation + s/2` (`s` the spacing) keeps every point within `s/2` of
//! it at least `inflation` from the obstacles, as the true distance is 1-Lipschitz and the
//! field's value is a lower bound of it (crate::field). So a route this module returns keeps
//! the inflation everywhere, not only at its vertices.

use crate::error::{ErrorKind, MapError};
use crate::field::Field;
use crate::map::Map;
use shapeplan_core::error::number as num;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A route on the map: a polyline from the start to the goal.
#[derive(Clone, Debug, PartialEq)]
pub struct Route {
    /// Its vertices, the start first and the goal last, m.
    pub points: Vec<[f64; 2]>,
    /// The clearance it was searched for (footprint radius at rest + margin), m.
    pub inflation: f64,
    /// Cells A* expanded (0 when the straight line holds).
    pub expanded: usize,
}

impl Route {
    /// Its length, m.
    pub fn length(&self) -> f64 {
        self.points
            .windows(2)
            .map(|w| dist(w[0], w[1]))
            .sum::<f64>()
    }

    /// The least clearance bound of the obstacles along the route, sampled every half cell
    /// of `map` (the obstacles' distance, not the footprint's), m.
    pub fn clearance(&self, map: &Map) -> f64 {
        let f = map.field();
        let step = map.grid().resolution() / 2.0;
        let mut best = f.clearance(self.points[0]);
        for w in self.points.windows(2) {
            let n = (dist(w[0], w[1]) / step).ceil().max(1.0) as usize;
            for k in 1..=n {
                best = best.min(f.clearance(lerp(w[0], w[1], k as f64 / n as f64)));
            }
        }
        best
    }
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

fn lerp(a: [f64; 2], b: [f64; 2], t: f64) -> [f64; 2] {
    [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
}

/// A region where the route keeps more clearance than its inflation: the repair of a planned
/// motion that came too near an obstacle there (crate::navigate, docs/navigation.md,
/// "Repair"). Every point of the route within `radius` of `at` keeps `extra` m more.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tighten {
    /// The centre, world x, y (m): where the planned footprint came too near.
    pub at: [f64; 2],
    /// The region's radius, m.
    pub radius: f64,
    /// The clearance added there, m.
    pub extra: f64,
}

/// The clearance a route point `p` needs: `inflation`, plus the largest `extra` of the
/// tightenings whose region holds `p`, less `s/2` of the sample spacing's allowance below.
fn need_at(inflation: f64, tight: &[Tighten], p: [f64; 2]) -> f64 {
    tight
        .iter()
        .filter(|t| dist(t.at, p) <= t.radius)
        .map(|t| t.extra)
        .fold(inflation, |a, e| a.max(inflation + e))
}

/// Whether every point of the segment `a b` is at least its need ([`need_at`]) from the
/// obstacles of `f` (samples at most `step` apart, each with the need plus half the spacing;
/// a tightened region's need is taken at the sample, so its edge is kept to half a sample).
fn segment_clear(
    f: &Field,
    step: f64,
    a: [f64; 2],
    b: [f64; 2],
    inflation: f64,
    tight: &[Tighten],
) -> bool {
    let len = dist(a, b);
    let n = (len / step).ceil().max(1.0) as usize;
    let s = len / n as f64;
    (0..=n).all(|k| {
        let p = lerp(a, b, k as f64 / n as f64);
        f.clearance(p) >= need_at(inflation, tight, p) + s / 2.0
    })
}

/// An open-list entry: a node and its `f = g + h`, ordered so the heap pops the least `f`.
#[derive(PartialEq)]
struct Open(f64, usize);
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

/// The route from `start` to `goal` on `map` for a robot that needs `inflation` (m) of
/// clearance all along it. `file` names the scenario or map file in errors; the fields are
/// `navigation.start` and `navigation.goal`.
///
/// Errors: the start or goal off the map ([`ErrorKind::OffMap`]), inside an obstacle or
/// nearer to one than `inflation` ([`ErrorKind::Blocked`]), no route ([`ErrorKind::Unreachable`]),
/// a negative or non-finite inflation ([`ErrorKind::Invalid`]).
pub fn search(
    map: &Map,
    start: [f64; 2],
    goal: [f64; 2],
    inflation: f64,
    file: &str,
) -> Result<Route, MapError> {
    search_tightened(map, start, goal, inflation, &[], file)
}

/// [`search`] with more clearance kept in the regions `tight` (the repair's re-route,
/// crate::navigate). The start and the goal are checked for `inflation` alone (they are
/// where they are); every other point of the route keeps its need in the regions, so a
/// route through a region that cannot keep it goes round it or is
/// [`ErrorKind::Unreachable`].
pub fn search_tightened(
    map: &Map,
    start: [f64; 2],
    goal: [f64; 2],
    inflation: f64,
    tight: &[Tighten],
    file: &str,
) -> Result<Route, MapError> {
    if !(inflation.is_finite() && inflation >= 0.0) {
        return Err(MapError::new(
            ErrorKind::Invalid,
            file,
            "navigation.margin",
            format!("the inflation {inflation} m must be finite and ≥ 0"),
        ));
    }
    let grid = map.grid();
    let field = map.field();
    for (name, p) in [("navigation.start", start), ("navigation.goal", goal)] {
        grid.check_point(file, name, p)?;
        let c = field.clearance(p);
        if c < inflation {
            return Err(MapError::new(
                ErrorKind::Blocked,
                file,
                name,
                format!(
                    "({}, {}) is {} m from an obstacle or the map's edge; the footprint \
                     needs {} m (its radius at rest, the margin and the map's slack)",
                    num(p[0]),
                    num(p[1]),
                    length(c),
                    length(inflation)
                ),
            ));
        }
    }
    let r = grid.resolution();
    let step = r / 2.0;
    let route = |points: Vec<[f64; 2]>, expanded| Route {
        points,
        inflation,
        expanded,
    };
    if segment_clear(field, step, start, goal, inflation, tight) {
        return Ok(route(vec![start, goal], 0));
    }
    let (w, h) = (grid.width(), grid.height());
    let n = w * h;
    // Nodes: the cells, then the start and the goal.
    let (s_node, g_node) = (n, n + 1);
    let pos = |k: usize| -> [f64; 2] {
        match k {
            _ if k == s_node => start,
            _ if k == g_node => goal,
            _ => grid.center(k % w, k / w),
        }
    };
    let passable: Vec<bool> = (0..n)
        .map(|k| field.clearance(pos(k)) >= need_at(inflation, tight, pos(k)) + step / 2.0)
        .collect();
    let mut g = vec![f64::INFINITY; n + 2];
    let mut parent = vec![usize::MAX; n + 2];
    let mut closed = vec![false; n + 2];
    let mut open = BinaryHeap::new();
    let heur = |k: usize| dist(pos(k), goal);
    g[s_node] = 0.0;
    open.push(Open(heur(s_node), s_node));
    // The cells within two cells of a point, for the start's and the goal's edges.
    let near = |p: [f64; 2]| -> Vec<usize> {
        let Some((ci, cj)) = grid.cell_of(p) else {
            return Vec::new();
        };
        let mut out = Vec::new();
        for j in cj.saturating_sub(2)..(cj + 3).min(h) {
            for i in ci.saturating_sub(2)..(ci + 3).min(w) {
                out.push(j * w + i);
            }
        }
        out
    };
    let near_goal = near(goal);
    let mut expanded = 0;
    let mut neighbours = Vec::with_capacity(25);
    while let Some(Open(_, k)) = open.pop() {
        if closed[k] {
            continue;
        }
        closed[k] = true;
        if k == g_node {
            break;
        }
        expanded += 1;
        neighbours.clear();
        if k == s_node {
            neighbours.extend(near(start));
        } else {
            let (i, j) = (k % w, k / w);
            for (di, dj) in [
                (-1, 0),
                (1, 0),
                (0, -1),
                (0, 1),
                (-1, -1),
                (-1, 1),
                (1, -1),
                (1, 1),
            ] {
                let (a, b) = (i as isize + di, j as isize + dj);
                if a >= 0 && b >= 0 && (a as usize) < w && (b as usize) < h {
                    neighbours.push(b as usize * w + a as usize);
                }
            }
            if near_goal.contains(&k) {
                neighbours.push(g_node);
            }
        }
        for &m in &neighbours {
            if closed[m] || (m < n && !passable[m]) {
                continue;
            }
            let d = dist(pos(k), pos(m));
            let cost = g[k] + d;
            if cost < g[m] && segment_clear(field, step, pos(k), pos(m), inflation, tight) {
                g[m] = cost;
                parent[m] = k;
                open.push(Open(cost + heur(m), m));
            }
        }
    }
    if !closed[g_node] {
        return Err(MapError::new(
            ErrorKind::Unreachable,
            file,
            "navigation.goal",
            format!(
                "({}, {}) cannot be reached from ({}, {}) with {} m of clearance \
                 (the footprint's radius at rest, the margin and the map's slack; {expanded} cells searched)",
                num(goal[0]),
                num(goal[1]),
                num(start[0]),
                num(start[1]),
                length(inflation)
            ),
        ));
    }
    let mut path = vec![g_node];
    while let Some(&k) = path.last() {
        if k == s_node {
            break;
        }
        path.push(parent[k]);
    }
    path.reverse();
    let cells: Vec<[f64; 2]> = path.into_iter().map(pos).collect();
    // String pulling: from each kept vertex, the farthest vertex of the A* route whose leg
    // holds (each A* edge holds, so every step moves on at least one vertex).
    let mut points = vec![cells[0]];
    let mut i = 0;
    while i + 1 < cells.len() {
        let mut j = cells.len() - 1;
        while j > i + 1 && !segment_clear(field, step, cells[i], cells[j], inflation, tight) {
            j -= 1;
        }
        points.push(cells[j]);
        i = j;
    }
    Ok(route(points, expanded))
}

/// A length as an error prints it: millimetres where that reads well, else
/// [`shapeplan_core::error::number`] (`1e300`, not 301 digits).
fn length(x: f64) -> String {
    if x.is_finite() && x.abs() < 1e6 {
        format!("{x:.3}")
    } else {
        num(x)
    }
}
