//! The sensor→motion map of paper Fig. 7: which of the 8 motions the controller chooses in
//! each input state, drawn from its 256-entry motion table (`Controller::table()`).
//!
//! [`MapFigure`] shows the paper's 48 representative states: 12 obstacle patterns ([`PATTERNS`])
//! × 4 target directions (front, right, back, left). The paper does not list its 12 patterns;
//! here they are no obstacle, each of the 6 directions alone (left, front-left, front,
//! front-right, right, back), and 5 combinations a robot meets at one convex obstacle or wall:
//! left + front-left and front-right + right (sliding along a wall), front-left + front and
//! front + front-right (meeting a corner or an edge at a slant), and front-left + front +
//! front-right (a wall head on, which fires all three forward rays). Left + right, a corridor,
//! is left out: the worlds keep gaps wider than two sensor ranges, so it is rare.
//!
//! [`TableFigure`] shows all 256 states as a 16 × 16 grid: the column is x0..x3 (left,
//! front-left, front, front-right), the row is x4 x5 (right, back) and the target sector.
//! Given the states the controller senses in a world ([`TableFigure::sensed`]), it fades the
//! others: there its motion is whatever its rows happen to give, never tried in that world.
//!
//! Every cell has the motion's colour ([`MOTION_COLORS`]) and its glyph ([`glyph`]): the path of
//! the robot's centre with the robot's front up — a straight arrow for Forward and Backward,
//! arcs about the standing wheel for the four turning motions. A rotation in place is the
//! robot's front (a spoke up from the centre) and the half turn it sweeps, arrowed and lightly
//! filled, on the right for Rotation-Right (clockwise) and on the left for Rotation-Left: two
//! near-full circles told apart only by their arrowheads looked alike at the map's size, a
//! half disc on one side or the other does not. A legend names the motions with the codes of
//! `Motion::name()`.

use gatebot_core::ehw::states::StateSet;
use gatebot_core::sim::robot::Motion;

use crate::Figure;
use crate::canvas::{Canvas, Color, INK, MUTED, Point, Style, TextStyle};

/// The colour of each motion by code (the Okabe–Ito palette, safe for colour-blind readers).
pub const MOTION_COLORS: [Color; 8] = [
    Color::hex(0x0072b2), // Forward: blue
    Color::hex(0x56b4e9), // Forward-Left: sky blue
    Color::hex(0x009e73), // Forward-Right: bluish green
    Color::hex(0xe69f00), // Rotation-Right: orange
    Color::hex(0xf0e442), // Rotation-Left: yellow
    Color::hex(0xcc79a7), // Backward-Left: reddish purple
    Color::hex(0xd55e00), // Backward-Right: vermilion
    Color::hex(0x4d4d4d), // Backward: dark grey
];

/// The 12 obstacle patterns of the map: the proximity bits x0..x5 (left, front-left, front,
/// front-right, right, back) and a short label.
pub const PATTERNS: [(u8, &str); 12] = [
    (0b000000, "none"),
    (0b000001, "L"),
    (0b000010, "FL"),
    (0b000100, "F"),
    (0b001000, "FR"),
    (0b010000, "R"),
    (0b100000, "B"),
    (0b000011, "L+FL"),
    (0b000110, "FL+F"),
    (0b001100, "F+FR"),
    (0b011000, "FR+R"),
    (0b001110, "FL+F+FR"),
];

/// The target sectors by code x6 + 2·x7.
pub const SECTORS: [&str; 4] = ["front", "right", "back", "left"];

/// Bearing of each proximity direction x0..x5, degrees clockwise from the heading.
const DIRECTIONS_DEG: [f64; 6] = [-90.0, -45.0, 0.0, 45.0, 90.0, 180.0];

/// Bearing of the centre of each target sector, degrees clockwise from the heading.
const SECTOR_DEG: [f64; 4] = [0.0, 90.0, 180.0, -90.0];

const OBSTACLE: Color = Color::hex(0x3c4043);
const TARGET: Color = Color::hex(0xd93025);

/// Draws the glyph of `motion` centred on `center`, about `size` pixels across, in `color`.
pub fn glyph(c: &mut dyn Canvas, center: Point, size: f64, motion: Motion, color: Color) {
    let u = size / 2.0;
    let arc = |from: f64, to: f64, f: &dyn Fn(f64) -> Point| -> Vec<Point> {
        (0..=24)
            .map(|i| f(from + (to - from) * i as f64 / 24.0))
            .collect()
    };
    // screen coordinates, y down, the robot's front up
    let r = 1.0;
    let mut path: Vec<Point> = match motion {
        Motion::Forward => vec![(0.0, 1.0), (0.0, -1.0)],
        Motion::Backward => vec![(0.0, -1.0), (0.0, 1.0)],
        // about the left wheel at (−r, 0): up and to the left
        Motion::ForwardLeft => arc(0.0, 100f64.to_radians(), &|t| {
            (-r + r * t.cos(), -r * t.sin())
        }),
        Motion::ForwardRight => arc(0.0, 100f64.to_radians(), &|t| {
            (r - r * t.cos(), -r * t.sin())
        }),
        // backwards about the standing wheel: down and to the same side
        Motion::BackwardLeft => arc(0.0, 100f64.to_radians(), &|t| {
            (-r + r * t.cos(), r * t.sin())
        }),
        Motion::BackwardRight => arc(0.0, 100f64.to_radians(), &|t| {
            (r - r * t.cos(), r * t.sin())
        }),
        // turning in place: the robot's front (a spoke up from the centre), then the half
        // turn it sweeps, clockwise on the screen (to the right) or counter-clockwise
        Motion::RotationRight | Motion::RotationLeft => {
            let side = if motion == Motion::RotationRight {
                1.0
            } else {
                -1.0
            };
            let mut p = vec![(0.0, 0.0)];
            p.extend(arc(0.0, std::f64::consts::PI, &|t| {
                (side * t.sin(), -t.cos())
            }));
            p
        }
    };
    let rotation = matches!(motion, Motion::RotationRight | Motion::RotationLeft);
    // fit the path's bounding box into the middle 70 % of the glyph
    let (mut lo, mut hi) = ((f64::MAX, f64::MAX), (f64::MIN, f64::MIN));
    for p in &path {
        lo = (lo.0.min(p.0), lo.1.min(p.1));
        hi = (hi.0.max(p.0), hi.1.max(p.1));
    }
    let extent = (hi.0 - lo.0).max(hi.1 - lo.1).max(1e-9);
    let k = 1.3 * u / extent;
    // a rotation keeps its centre on the glyph's, so that its half turn lies on its side
    let mid = if rotation {
        (0.0, 0.0)
    } else {
        ((lo.0 + hi.0) / 2.0, (lo.1 + hi.1) / 2.0)
    };
    for p in &mut path {
        *p = (center.0 + (p.0 - mid.0) * k, center.1 + (p.1 - mid.1) * k);
    }
    if rotation {
        // the half disc swept, lightly filled: at small size its side tells the two apart
        c.polygon(&path, &Style::fill(color.alpha(0.3)).class("glyph-sweep"));
    }
    let n = path.len();
    let (end, before) = (path[n - 1], path[n - 2]);
    let (dx, dy) = (end.0 - before.0, end.1 - before.1);
    let len = (dx * dx + dy * dy).sqrt().max(1e-9);
    let (ux, uy) = (dx / len, dy / len);
    let head = 0.5 * u;
    // stop the shaft inside the arrowhead so its round cap does not show past the tip
    path[n - 1] = (end.0 - ux * head * 0.5, end.1 - uy * head * 0.5);
    let width = (0.16 * u).max(1.2);
    c.polyline(&path, &Style::stroke(color, width).class("glyph"));
    let tip = (end.0 + ux * head * 0.45, end.1 + uy * head * 0.45);
    let base = (end.0 - ux * head * 0.55, end.1 - uy * head * 0.55);
    let (nx, ny) = (-uy * head * 0.5, ux * head * 0.5);
    c.polygon(
        &[tip, (base.0 + nx, base.1 + ny), (base.0 - nx, base.1 - ny)],
        &Style::fill(color).class("glyph-head"),
    );
}

/// A small robot seen from above, front up, with a dark mark at each direction of `obstacles`
/// (bits x0..x5) and a red dot at the centre of target sector `sector`, if given.
fn robot_icon(c: &mut dyn Canvas, center: Point, r: f64, obstacles: u8, sector: Option<usize>) {
    let at = |deg: f64, d: f64| {
        let b = deg.to_radians();
        (center.0 + d * b.sin(), center.1 - d * b.cos())
    };
    c.circle(
        center,
        r,
        &Style::fill(Color::WHITE).outlined(INK, 1.4).class("icon"),
    );
    c.line(center, at(0.0, r), &Style::stroke(INK, 1.4));
    if sector.is_none() {
        for (i, deg) in DIRECTIONS_DEG.iter().enumerate() {
            if obstacles >> i & 1 == 1 {
                let b = deg.to_radians();
                let (tx, ty) = (b.cos(), b.sin()); // the tangent on the screen
                let p = at(*deg, r + 5.5);
                let h = 5.0;
                c.line(
                    (p.0 - tx * h, p.1 - ty * h),
                    (p.0 + tx * h, p.1 + ty * h),
                    &Style::stroke(OBSTACLE, 4.0).class("icon-obstacle"),
                );
            } else {
                c.circle(at(*deg, r + 5.5), 1.3, &Style::fill(Color::hex(0xbdc1c6)));
            }
        }
    }
    if let Some(s) = sector {
        c.circle(
            at(SECTOR_DEG[s], r + 7.0),
            4.0,
            &Style::fill(TARGET).class("icon-target"),
        );
    }
}

fn cell(c: &mut dyn Canvas, at: Point, size: f64, code: u8, glyph_size: f64) {
    let color = MOTION_COLORS[(code & 7) as usize];
    let (x, y) = at;
    c.polygon(
        &[(x, y), (x + size, y), (x + size, y + size), (x, y + size)],
        &Style::fill(color).class("cell"),
    );
    glyph(
        c,
        (x + size / 2.0, y + size / 2.0),
        glyph_size,
        Motion::from_code(code),
        color.ink(),
    );
}

/// Fades the cell at `at`: its state was never sensed.
fn veil(c: &mut dyn Canvas, at: Point, size: f64) {
    let (x, y) = at;
    c.polygon(
        &[(x, y), (x + size, y), (x + size, y + size), (x, y + size)],
        &Style::fill(UNSENSED).class("unsensed"),
    );
}

/// The colour legend: a swatch with glyph and `code name` for each motion, in `columns`.
fn legend(c: &mut dyn Canvas, at: Point, columns: usize, col_width: f64) {
    let text = TextStyle::new(12.5, INK).class("legend-label");
    for m in Motion::ALL {
        let i = m as usize;
        let (col, row) = (i % columns, i / columns);
        let x = at.0 + col as f64 * col_width;
        let y = at.1 + row as f64 * 32.0;
        let color = MOTION_COLORS[i];
        let s = 24.0;
        c.polygon(
            &[(x, y), (x + s, y), (x + s, y + s), (x, y + s)],
            &Style::fill(color).class("legend-swatch"),
        );
        glyph(c, (x + s / 2.0, y + s / 2.0), 18.0, m, color.ink());
        c.text((x + s + 8.0, y + 17.0), &format!("{i} {}", m.name()), &text);
    }
}

/// Fig. 7: the 48 representative states.
#[derive(Debug, Clone, Copy)]
pub struct MapFigure<'a> {
    /// The motion code of every input state.
    pub table: &'a [u8; 256],
    /// A name for the title (the controller), if any.
    pub name: Option<&'a str>,
}

const M_CELL: f64 = 60.0;
const M_LEFT: f64 = 150.0;
const M_TOP: f64 = 148.0;

impl<'a> MapFigure<'a> {
    /// The map of `table`.
    pub fn new(table: &'a [u8; 256]) -> Self {
        Self { table, name: None }
    }

    /// The input state of pattern column `col` and target row `row`.
    pub fn state(col: usize, row: usize) -> u8 {
        PATTERNS[col].0 | (row as u8) << 6
    }
}

impl Figure for MapFigure<'_> {
    fn size(&self) -> (f64, f64) {
        (M_LEFT + 12.0 * M_CELL + 30.0, M_TOP + 4.0 * M_CELL + 130.0)
    }

    fn draw(&self, c: &mut dyn Canvas) {
        let title = match self.name {
            Some(n) => format!("Sensor → motion map, 48 representative states — {n}"),
            None => "Sensor → motion map, 48 representative states".to_string(),
        };
        c.text(
            (20.0, 30.0),
            &title,
            &TextStyle::new(17.0, INK).class("title"),
        );
        let head = TextStyle::new(12.0, MUTED);
        c.text(
            (M_LEFT, 56.0),
            "obstacle within 30 cm (robot seen from above, front up)",
            &head,
        );
        c.text((20.0, M_TOP - 12.0), "target direction", &head);
        for (col, (bits, label)) in PATTERNS.iter().enumerate() {
            let x = M_LEFT + col as f64 * M_CELL + M_CELL / 2.0;
            robot_icon(c, (x, 94.0), 13.0, *bits, None);
            c.text(
                (x, M_TOP - 12.0),
                label,
                &TextStyle::new(11.5, INK).middle().class("pattern-label"),
            );
        }
        for (row, name) in SECTORS.iter().enumerate() {
            let y = M_TOP + row as f64 * M_CELL;
            robot_icon(c, (M_LEFT - 30.0, y + M_CELL / 2.0), 11.0, 0, Some(row));
            c.text(
                (M_LEFT - 58.0, y + M_CELL / 2.0 + 4.5),
                name,
                &TextStyle::new(13.0, INK).end().class("sector-label"),
            );
            for col in 0..PATTERNS.len() {
                let x = M_LEFT + col as f64 * M_CELL;
                let code = self.table[Self::state(col, row) as usize];
                cell(c, (x + 1.0, y + 1.0), M_CELL - 2.0, code, 34.0);
            }
        }
        let below = M_TOP + 4.0 * M_CELL + 30.0;
        legend(c, (M_LEFT, below), 4, 190.0);
    }
}

/// All 256 input states as a 16 × 16 grid.
#[derive(Debug, Clone, Copy)]
pub struct TableFigure<'a> {
    /// The motion code of every input state.
    pub table: &'a [u8; 256],
    /// A name for the title (the controller), if any.
    pub name: Option<&'a str>,
    /// The states the controller senses in a world, and the world's name: the others are
    /// drawn faded.
    pub sensed: Option<(&'a StateSet, &'a str)>,
}

/// The veil over a cell whose state was never sensed.
const UNSENSED: Color = Color::WHITE.alpha(0.72);

const T_CELL: f64 = 30.0;
const T_LEFT: f64 = 150.0;
const T_TOP: f64 = 150.0;

impl<'a> TableFigure<'a> {
    /// The grid of `table`.
    pub fn new(table: &'a [u8; 256]) -> Self {
        Self {
            table,
            name: None,
            sensed: None,
        }
    }

    /// The grid, with the states not in `sensed` (those never sensed in `world`) faded.
    pub fn sensed(self, sensed: &'a StateSet, world: &'a str) -> Self {
        Self {
            sensed: Some((sensed, world)),
            ..self
        }
    }

    /// The input state in column `col` (x0..x3) and row `row` (x4, x5, then the sector).
    pub fn state(col: usize, row: usize) -> u8 {
        (col | row << 4) as u8
    }

    /// The pixel of the top-left corner of the cell of `col`, `row` (a gap between sectors).
    fn corner(col: usize, row: usize) -> Point {
        (
            T_LEFT + col as f64 * T_CELL + (col / 4) as f64 * 4.0,
            T_TOP + row as f64 * T_CELL + (row / 4) as f64 * 6.0,
        )
    }
}

impl Figure for TableFigure<'_> {
    fn size(&self) -> (f64, f64) {
        (
            T_LEFT + 16.0 * T_CELL + 12.0 + 40.0 + 200.0,
            T_TOP + 16.0 * T_CELL + 18.0 + 70.0,
        )
    }

    fn draw(&self, c: &mut dyn Canvas) {
        let title = match self.name {
            Some(n) => format!("Motion of all 256 input states — {n}"),
            None => "Motion of all 256 input states".to_string(),
        };
        c.text(
            (20.0, 30.0),
            &title,
            &TextStyle::new(17.0, INK).class("title"),
        );
        let label = TextStyle::new(11.5, INK);
        let on = Style::fill(OBSTACLE).class("bit");
        let off = Style::fill(Color::WHITE).outlined(Color::hex(0xbdc1c6), 1.0);
        // column header: one line of dots per bit x0..x3
        for (bit, name) in ["left x0", "front-left x1", "front x2", "front-right x3"]
            .iter()
            .enumerate()
        {
            let y = 62.0 + bit as f64 * 18.0;
            c.text((T_LEFT - 10.0, y + 4.0), name, &label.end());
            for col in 0..16 {
                let (x, _) = Self::corner(col, 0);
                let style = if col >> bit & 1 == 1 { &on } else { &off };
                c.circle((x + T_CELL / 2.0, y), 4.5, style);
            }
        }
        // row header: the sector, then dots for x4 (right) and x5 (back)
        let (rx, bx) = (T_LEFT - 40.0, T_LEFT - 18.0);
        c.text((rx, T_TOP - 10.0), "R", &label.middle());
        c.text((bx, T_TOP - 10.0), "B", &label.middle());
        c.text((20.0, T_TOP - 10.0), "target", &TextStyle::new(11.5, MUTED));
        for row in 0..16 {
            let (_, y) = Self::corner(0, row);
            let cy = y + T_CELL / 2.0;
            for (bit, x) in [(0, rx), (1, bx)] {
                let style = if row >> bit & 1 == 1 { &on } else { &off };
                c.circle((x, cy), 4.5, style);
            }
            if row % 4 == 0 {
                let (_, y2) = Self::corner(0, row + 3);
                c.text(
                    (20.0, (y + y2 + T_CELL) / 2.0 + 4.5),
                    SECTORS[row / 4],
                    &TextStyle::new(13.0, INK).class("sector-label"),
                );
            }
            for col in 0..16 {
                let state = Self::state(col, row);
                let (x, y) = Self::corner(col, row);
                cell(
                    c,
                    (x + 1.0, y + 1.0),
                    T_CELL - 2.0,
                    self.table[state as usize],
                    18.0,
                );
                if self.sensed.is_some_and(|(v, _)| !v.contains(state)) {
                    veil(c, (x + 1.0, y + 1.0), T_CELL - 2.0);
                }
            }
        }
        let (gx, _) = Self::corner(15, 0);
        let lx = gx + T_CELL + 40.0;
        legend(c, (lx, T_TOP), 1, 190.0);
        if let Some((v, world)) = self.sensed {
            let y = T_TOP + 8.0 * 32.0 + 16.0;
            cell(c, (lx, y), 24.0, 0, 18.0);
            veil(c, (lx, y), 24.0);
            let text = TextStyle::new(12.5, INK);
            c.text(
                (lx + 32.0, y + 10.0),
                &format!("never sensed in {world}"),
                &text,
            );
            let count = format!("({} of 256 sensed)", v.count());
            c.text((lx + 32.0, y + 26.0), &count, &TextStyle::new(11.0, MUTED));
        }
        let (_, gy) = Self::corner(0, 15);
        c.text(
            (T_LEFT, gy + T_CELL + 28.0),
            "input state x = Σ xi·2^i: column x0..x3, row x4 x5 and the target sector x6 + 2·x7",
            &TextStyle::new(11.5, MUTED),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record;

    #[test]
    fn patterns_are_distinct_and_documented() {
        let mut bits: Vec<u8> = PATTERNS.iter().map(|p| p.0).collect();
        bits.sort_unstable();
        bits.dedup();
        assert_eq!(bits.len(), 12);
        assert!(bits.iter().all(|b| *b < 64));
    }

    /// With the states sensed in a world, every other cell is veiled, and so is the legend's
    /// sample; without, none is.
    #[test]
    fn table_veils_exactly_the_states_never_sensed() {
        use gatebot_core::sim::robot::Pose;
        use gatebot_core::sim::task::{Observer, StepRecord};
        let table = [3u8; 256];
        let mut sensed = StateSet::default();
        for x in [0u8, 5, 64, 255] {
            sensed.step(&StepRecord {
                leg: 0,
                from: Pose::default(),
                inputs: x,
                motion: Motion::from_code(0),
                to: Pose::default(),
                hit: false,
            });
        }
        let plain = record(&TableFigure::new(&table));
        assert_eq!(plain.with_class("cell").count(), 256);
        assert_eq!(plain.with_class("unsensed").count(), 0);
        let veiled = record(&TableFigure::new(&table).sensed(&sensed, "convex"));
        assert_eq!(veiled.with_class("unsensed").count(), 256 - 4 + 1);
        assert!(
            veiled
                .texts()
                .iter()
                .any(|t| t.contains("never sensed in convex"))
        );
    }

    #[test]
    fn map_draws_48_cells_in_the_table_colours() {
        let mut table = [0u8; 256];
        for (x, m) in table.iter_mut().enumerate() {
            *m = (x % 8) as u8;
        }
        let r = record(&MapFigure::new(&table));
        let cells: Vec<_> = r.with_class("cell").collect();
        assert_eq!(cells.len(), 48);
        // cells go row by row: row 1 (target right), column 3 (front) is cell 12 + 3, the
        // state 0b100 | 1 << 6 = 68, whose motion here is 68 % 8 = 4
        assert_eq!(MapFigure::state(3, 1), 68);
        let expected = MOTION_COLORS[4];
        match cells[12 + 3] {
            crate::recording::Item::Polygon(_, s) => assert_eq!(s.fill, Some(expected)),
            _ => panic!("a cell is a polygon"),
        }
        assert_eq!(r.with_class("legend-swatch").count(), 8);
    }

    #[test]
    fn table_covers_every_state_once() {
        let mut seen = [false; 256];
        for row in 0..16 {
            for col in 0..16 {
                let s = TableFigure::state(col, row) as usize;
                assert!(!seen[s]);
                seen[s] = true;
            }
        }
        let table = [3u8; 256];
        assert_eq!(
            record(&TableFigure::new(&table)).with_class("cell").count(),
            256
        );
    }

    /// Rotation-Right's half turn lies right of the glyph's centre, Rotation-Left's left of it.
    #[test]
    fn the_rotations_sweep_opposite_sides() {
        let side = |m: Motion| {
            let mut r = crate::Recording::new(40.0, 40.0);
            glyph(&mut r, (20.0, 20.0), 30.0, m, Color::BLACK);
            let sweep: Vec<Point> = r
                .with_class("glyph-sweep")
                .flat_map(|i| i.points())
                .collect();
            assert!(sweep.len() > 10, "{m:?}");
            let xs: Vec<f64> = sweep[1..].iter().map(|p| p.0 - 20.0).collect();
            (
                xs.iter().cloned().fold(f64::INFINITY, f64::min),
                xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            )
        };
        let (lo, hi) = side(Motion::RotationRight);
        assert!(lo > -1e-9 && hi > 5.0, "{lo} {hi}");
        let (lo, hi) = side(Motion::RotationLeft);
        assert!(hi < 1e-9 && lo < -5.0, "{lo} {hi}");
        let mut r = crate::Recording::new(40.0, 40.0);
        glyph(&mut r, (20.0, 20.0), 30.0, Motion::Forward, Color::BLACK);
        assert_eq!(r.with_class("glyph-sweep").count(), 0);
    }

    #[test]
    fn every_glyph_has_a_shaft_and_a_head_inside_its_box() {
        for m in Motion::ALL {
            let mut r = crate::Recording::new(40.0, 40.0);
            glyph(&mut r, (20.0, 20.0), 30.0, m, Color::BLACK);
            assert_eq!(r.with_class("glyph").count(), 1);
            assert_eq!(r.with_class("glyph-head").count(), 1);
            for item in &r.items {
                for p in item.points() {
                    assert!(
                        (2.0..=38.0).contains(&p.0) && (2.0..=38.0).contains(&p.1),
                        "{m:?} {p:?}"
                    );
                }
            }
        }
    }
}
