//! The robot (paper §2, SPEC §2): a disc of diameter 25 cm with 10 one-bit IR sensors folded
//! into 6 proximity variables, a vision sensor giving the target's 90° sector, and two driven
//! wheels performing the 8 motions of the paper's Fig. 7 as exact differential-drive arcs.
//!
//! A [`Scene`] is a world made ready for simulation: its edges (walls and obstacles) and the
//! robot's geometry. [`Scene::sense`] gives the 8 input bits of the controller at a pose and
//! [`Scene::advance`] applies one motion with a swept-disc collision test: a step whose swept
//! disc touches an edge is a hit and leaves the robot where it was, so nothing tunnels. Both
//! take a [`Frame`], which carries the heading as a unit vector from step to step.

use std::f64::consts::{PI, TAU};

use crate::sim::geom::{Arc, Segment, Vec2, wrap_angle};
use crate::sim::params::ModelParams;
use crate::sim::wide::{self, Kernel};

/// Position and heading (radians counter-clockwise from +x) of the robot's centre.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose {
    /// Centre, x.
    pub x: f64,
    /// Centre, y.
    pub y: f64,
    /// Heading, radians counter-clockwise from +x.
    pub heading: f64,
}

impl Pose {
    /// The pose at `(x, y)` facing `heading` radians.
    pub const fn new(x: f64, y: f64, heading: f64) -> Self {
        Self { x, y, heading }
    }

    /// The centre as a point.
    pub fn position(&self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }
}

/// The robot as the simulator carries it from step to step: its pose and the unit vector of
/// its heading. Sensing and motion read only the vector, which each motion turns by a rotation
/// computed once per scene, so a step takes no sine or cosine; the angle in `pose` is turned by
/// the same angle beside it, for records and pictures, and never feeds back into the simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Position and heading angle, the angle in [−π, π).
    pub pose: Pose,
    /// (cos, sin) of the heading.
    pub dir: Vec2,
}

impl Frame {
    /// The frame of `pose`, its heading angle wrapped into [−π, π) if it is not already.
    pub fn new(pose: Pose) -> Self {
        let heading = if (-PI..PI).contains(&pose.heading) {
            pose.heading
        } else {
            wrap_angle(pose.heading)
        };
        Self {
            pose: Pose { heading, ..pose },
            dir: Vec2::from_angle(heading),
        }
    }

    /// The centre as a point.
    pub fn position(&self) -> Vec2 {
        self.pose.position()
    }

    /// The vector `v`, given in the robot's frame (x ahead, y to the left), in the world's.
    fn in_world(&self, v: Vec2) -> Vec2 {
        let Vec2 { x: c, y: s } = self.dir;
        Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
    }
}

/// The 8 motions and their codes (paper Fig. 7): the output `y0 + 2·y1 + 4·y2` of the EHW.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Motion {
    /// Both wheels forward.
    Forward = 0,
    /// Right wheel forward: an arc to the left about the left wheel.
    ForwardLeft = 1,
    /// Left wheel forward: an arc to the right about the right wheel.
    ForwardRight = 2,
    /// Wheels opposite: turn clockwise in place.
    RotationRight = 3,
    /// Wheels opposite: turn counter-clockwise in place.
    RotationLeft = 4,
    /// Right wheel backward: the reverse of Forward-Left.
    BackwardLeft = 5,
    /// Left wheel backward: the reverse of Forward-Right.
    BackwardRight = 6,
    /// Both wheels backward.
    Backward = 7,
}

impl Motion {
    /// All motions by code.
    pub const ALL: [Motion; 8] = [
        Motion::Forward,
        Motion::ForwardLeft,
        Motion::ForwardRight,
        Motion::RotationRight,
        Motion::RotationLeft,
        Motion::BackwardLeft,
        Motion::BackwardRight,
        Motion::Backward,
    ];

    /// The motion with code `c` (only the low 3 bits are read).
    pub fn from_code(c: u8) -> Motion {
        Self::ALL[(c & 7) as usize]
    }

    /// The paper's name.
    pub fn name(self) -> &'static str {
        [
            "Forward",
            "Forward-Left",
            "Forward-Right",
            "Rotation-Right",
            "Rotation-Left",
            "Backward-Left",
            "Backward-Right",
            "Backward",
        ][self as usize]
    }

    /// Travel of the (left, right) wheels in units of the step length `d` (SPEC §2).
    pub fn wheel_travel(self) -> (f64, f64) {
        match self {
            Motion::Forward => (1.0, 1.0),
            Motion::ForwardLeft => (0.0, 1.0),
            Motion::ForwardRight => (1.0, 0.0),
            Motion::RotationRight => (0.5, -0.5),
            Motion::RotationLeft => (-0.5, 0.5),
            Motion::BackwardLeft => (0.0, -1.0),
            Motion::BackwardRight => (-1.0, 0.0),
            Motion::Backward => (-1.0, -1.0),
        }
    }
}

/// Bearings of the 10 IR rays, degrees clockwise from the heading (SPEC §2).
pub const RAY_BEARINGS_DEG: [f64; 10] = [
    0.0, 36.0, 72.0, 108.0, 144.0, 180.0, -144.0, -108.0, -72.0, -36.0,
];

/// For each of the 6 proximity variables x0..x5 (left, front-left, front, front-right, right,
/// back), the mask of rays (bit k = ray k of [`RAY_BEARINGS_DEG`]) it ORs.
pub const FOLD: [u16; 6] = [
    1 << 7 | 1 << 8,          // left: −108°, −72°
    1 << 9,                   // front-left: −36°
    1 << 0,                   // front: 0°
    1 << 1,                   // front-right: +36°
    1 << 2 | 1 << 3,          // right: +72°, +108°
    1 << 4 | 1 << 5 | 1 << 6, // back: +144°, 180°, −144°
];

/// Folds the 10 ray bits into the 6 proximity bits x0..x5.
pub fn fold_rays(rays: u16) -> u8 {
    FOLDED.0[(rays & 0x3ff) as usize]
}

/// The rays of pattern `rays` whose proximity bit is already set: every ray of each variable
/// [`fold_rays`] makes 1. Testing those rays further cannot change the inputs.
fn settled(rays: u16) -> u16 {
    FOLDED.1[(rays & 0x3ff) as usize]
}

/// For every 10-bit ray pattern, [`fold_rays`] and [`settled`].
const FOLDED: ([u8; 1024], [u16; 1024]) = {
    let (mut folded, mut settled) = ([0u8; 1024], [0u16; 1024]);
    let mut rays = 0;
    while rays < 1024 {
        let mut i = 0;
        while i < 6 {
            if rays & FOLD[i] as usize != 0 {
                folded[rays] |= 1 << i;
                settled[rays] |= FOLD[i];
            }
            i += 1;
        }
        rays += 1;
    }
    (folded, settled)
};

/// The target's sector as seen from `pose` (SPEC §2): 0 front [−45°, 45°), 1 right
/// [45°, 135°), 2 back, 3 left [−135°, −45°), bearings clockwise from the heading.
pub fn target_sector(frame: &Frame, target: Vec2) -> u8 {
    sector_of(target - frame.position(), frame.dir)
}

/// The sector of direction `to` seen along the unit `heading`, without an angle: with
/// `u = heading · to` and `v = heading × to` (v > 0 to the left), the bearing is in [−45°, 45°)
/// exactly when −u < v ≤ u, and so on round the circle.
fn sector_of(to: Vec2, heading: Vec2) -> u8 {
    let (u, v) = (heading.dot(to), heading.cross(to));
    if v > -u && v <= u {
        0
    } else if v <= -u && v < u {
        1
    } else if v > u && v >= -u {
        3
    } else {
        2
    }
}

/// What one motion did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Step {
    /// The robot moved to this frame.
    Moved(Frame),
    /// The swept disc touched an edge; the robot stays where it was.
    Hit,
}

/// A world's walls and obstacles with the robot's geometry, ready for simulation.
#[derive(Debug, Clone)]
pub struct Scene {
    edges: Vec<Segment>,
    target: Vec2,
    radius: f64,
    range: f64,
    step_length: f64,
    /// Each ray's unit direction in the robot's frame (x ahead, y to the left): x, then y.
    ray_x: [f64; 10],
    ray_y: [f64; 10],
    /// Each motion, by code, as a whole step applies it.
    moves: [Move; 8],
    /// The wheels' gains, left and right: the share of a motion's travel each turns (1 and 1
    /// unless [`Scene::with_wheel_gains`]).
    wheel_gains: [f64; 2],
    /// Each edge as the near-edge filter and the ray tests read it, by edge index.
    prepared: Vec<Prepared>,
    /// The square of the centre distance within which an edge can matter to one step's
    /// sensing or motion.
    near2: f64,
    /// The square of the centre distance within which an edge can come within a robot radius
    /// of a path at most one step long: a robot radius + one step length (+ 1 nm).
    reach2: f64,
    grid: EdgeGrid,
    /// The broad phase of [`Scene::advance_fast`]: the edges within `reach` of each cell, a
    /// few of `grid`'s.
    reach_grid: EdgeGrid,
}

/// One motion as a step applies it, computed once from the model (SPEC §2).
#[derive(Debug, Clone, Copy)]
struct Move {
    /// Heading change, radians counter-clockwise: (r − l) / (2 · robot radius).
    dtheta: f64,
    /// (cos, sin) of `dtheta`: the rotation of the heading vector.
    turn: Vec2,
    /// The centre's displacement in the robot's frame at the start (x ahead, y to the left):
    /// the chord of the exact arc, `(ds, 0)` when straight, zero when turning in place.
    shift: Vec2,
    /// The centre's path.
    kind: MoveKind,
}

/// The shape of a motion's path.
#[derive(Debug, Clone, Copy)]
enum MoveKind {
    /// Turning in place.
    Point,
    /// Straight ahead or back.
    Line,
    /// An arc about the instantaneous centre, `rho` to the left of the heading (to the right
    /// when negative).
    Arc { rho: f64 },
}

impl Move {
    /// The motion whose (left, right) wheels travel `(l, r)` metres on a robot of `radius`.
    fn new(l: f64, r: f64, radius: f64) -> Self {
        let ds = (l + r) / 2.0;
        let dtheta = (r - l) / (2.0 * radius);
        let (sin, cos) = dtheta.sin_cos();
        let (shift, kind) = if ds == 0.0 {
            (Vec2::default(), MoveKind::Point)
        } else if dtheta == 0.0 {
            (Vec2::new(ds, 0.0), MoveKind::Line)
        } else {
            // the chord from (0, 0) to rho·(sin dθ, 1 − cos dθ); 1 − cos dθ as 2 sin²(dθ/2),
            // which does not cancel
            let rho = ds / dtheta;
            let half = (dtheta / 2.0).sin();
            (
                Vec2::new(rho * sin, 2.0 * rho * half * half),
                MoveKind::Arc { rho },
            )
        };
        Self {
            dtheta,
            turn: Vec2::new(cos, sin),
            shift,
            kind,
        }
    }
}

/// Each motion, by code, for wheels that travel `gains` of `step_length` on a robot of
/// `radius`.
fn moves(step_length: f64, radius: f64, [left, right]: [f64; 2]) -> [Move; 8] {
    Motion::ALL.map(|m| {
        let (l, r) = m.wheel_travel();
        Move::new(l * left * step_length, r * right * step_length, radius)
    })
}

/// An edge prepared for the hot loop: what the squared distance to a point and the ray tests
/// need, computed once.
#[derive(Debug, Clone, Copy)]
struct Prepared {
    /// `b − a`.
    d: Vec2,
    /// 1 / |b − a|², or 0 for an edge of no length (so its distance is that to `a`).
    inv_len2: f64,
    /// The bounding box: min x, max x, min y, max y.
    bbox: [f64; 4],
}

impl Prepared {
    fn new(e: &Segment) -> Self {
        let d = e.b - e.a;
        let len2 = d.dot(d);
        Self {
            d,
            inv_len2: if len2 > 0.0 { 1.0 / len2 } else { 0.0 },
            bbox: bounding_box(e),
        }
    }

    /// The squared distance from `p` to edge `e` (of which this is the preparation): a
    /// multiplication by the inverse squared length where [`Segment::dist_to_point`] divides,
    /// and no square root.
    fn dist2(&self, e: &Segment, p: Vec2) -> f64 {
        let q = p - e.a;
        let t = (q.dot(self.d) * self.inv_len2).clamp(0.0, 1.0);
        let off = q - self.d * t;
        off.dot(off)
    }
}

/// The broad phase: a uniform grid over the arena whose every cell lists the edges that can
/// lie within `near` of a point in the cell. Built once per scene.
#[derive(Debug, Clone)]
struct EdgeGrid {
    /// 1 / the cell's side.
    inv_cell: f64,
    nx: usize,
    ny: usize,
    /// For each cell, the range of `indices` holding its edges.
    spans: Vec<(u32, u32)>,
    indices: Vec<u32>,
    /// Every edge index, for points off the grid.
    all: Vec<u32>,
}

impl EdgeGrid {
    fn new(edges: &[Segment], near: f64) -> Self {
        let (mut max_x, mut max_y) = (0.0f64, 0.0f64);
        for e in edges {
            max_x = max_x.max(e.a.x).max(e.b.x);
            max_y = max_y.max(e.a.y).max(e.b.y);
        }
        let cell = (near / 8.0)
            .max((max_x * max_y / 65_536.0).sqrt())
            .max(1e-3);
        let nx = (max_x / cell).ceil().max(1.0) as usize;
        let ny = (max_y / cell).ceil().max(1.0) as usize;
        let reach = near + cell * std::f64::consts::FRAC_1_SQRT_2;
        let centre =
            |i: usize, j: usize| Vec2::new((i as f64 + 0.5) * cell, (j as f64 + 0.5) * cell);
        // each edge visits only the cells of its bounding box widened by `reach` (a cell more
        // each way against rounding), so that building costs the edges' area, not cells × edges;
        // the test is the same, so every cell lists the same edges in the same order
        let range = |lo: f64, hi: f64, n: usize| {
            let first = ((lo - reach) / cell - 1.5).floor().max(0.0) as usize;
            let last = (((hi + reach) / cell + 0.5).ceil().max(0.0) as usize).min(n - 1);
            first..=last
        };
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        for (k, e) in edges.iter().enumerate() {
            let [min_x, max_x, min_y, max_y] = bounding_box(e);
            let prepared = Prepared::new(e);
            for j in range(min_y, max_y, ny) {
                for i in range(min_x, max_x, nx) {
                    if prepared.dist2(e, centre(i, j)) <= reach * reach {
                        pairs.push(((j * nx + i) as u32, k as u32));
                    }
                }
            }
        }
        // by cell, and within a cell by edge (the order edges were pushed in)
        let mut counts = vec![0u32; nx * ny];
        for &(c, _) in &pairs {
            counts[c as usize] += 1;
        }
        let mut spans = Vec::with_capacity(nx * ny);
        let mut next = Vec::with_capacity(nx * ny);
        let mut start = 0u32;
        for &count in &counts {
            spans.push((start, count));
            next.push(start);
            start += count;
        }
        let mut indices = vec![0u32; pairs.len()];
        for &(c, k) in &pairs {
            let at = &mut next[c as usize];
            indices[*at as usize] = k;
            *at += 1;
        }
        Self {
            inv_cell: 1.0 / cell,
            nx,
            ny,
            spans,
            indices,
            all: (0..edges.len() as u32).collect(),
        }
    }

    /// The indices of the edges that can be within `near` of `p`.
    fn candidates(&self, p: Vec2) -> &[u32] {
        let (fx, fy) = (p.x * self.inv_cell, p.y * self.inv_cell);
        if !(fx >= 0.0 && fy >= 0.0 && fx < self.nx as f64 && fy < self.ny as f64) {
            return &self.all;
        }
        let (start, len) = self.spans[fy as usize * self.nx + fx as usize];
        &self.indices[start as usize..(start + len) as usize]
    }
}

impl Scene {
    /// The scene of the given edges and target for a robot of `model`.
    pub fn new(edges: Vec<Segment>, target: Vec2, model: &ModelParams) -> Self {
        let rays = RAY_BEARINGS_DEG.map(|b| Vec2::from_angle(-b.to_radians()));
        let radius = model.robot_radius();
        let near = radius + model.sensor_range.max(model.step_length);
        let reach = radius + model.step_length + 1e-9;
        // the two broad phases are built side by side: each is the same whichever ends first
        let (grid, reach_grid) = rayon::join(
            || EdgeGrid::new(&edges, near),
            || EdgeGrid::new(&edges, reach),
        );
        Self {
            grid,
            reach_grid,
            prepared: edges.iter().map(Prepared::new).collect(),
            edges,
            target,
            radius,
            range: model.sensor_range,
            step_length: model.step_length,
            ray_x: rays.map(|u| u.x),
            ray_y: rays.map(|u| u.y),
            moves: moves(model.step_length, radius, [1.0; 2]),
            wheel_gains: [1.0; 2],
            near2: near * near,
            reach2: reach * reach,
        }
    }

    /// The same scene for a robot whose left and right wheels turn `gains` (each in [0, 1])
    /// of a motion's travel: a weak motor, as the robot has measured it.
    pub fn with_wheel_gains(self, gains: [f64; 2]) -> Self {
        assert!(
            gains.iter().all(|g| (0.0..=1.0).contains(g)),
            "wheel gains in [0, 1]: a step never travels further than the model's"
        );
        Self {
            moves: moves(self.step_length, self.radius, gains),
            wheel_gains: gains,
            ..self
        }
    }

    /// The wheels' gains, left and right.
    pub fn wheel_gains(&self) -> [f64; 2] {
        self.wheel_gains
    }

    /// The walls and obstacle edges.
    pub fn edges(&self) -> &[Segment] {
        &self.edges
    }

    /// The target.
    pub fn target(&self) -> Vec2 {
        self.target
    }

    /// The squared distance from `p` to edge `k`.
    fn dist2(&self, k: u32, p: Vec2) -> f64 {
        self.prepared[k as usize].dist2(&self.edges[k as usize], p)
    }

    /// The edges close enough to `p` to meet a ray or the swept disc of one step.
    fn near_edges(&self, p: Vec2) -> impl Iterator<Item = &Segment> + '_ {
        self.grid
            .candidates(p)
            .iter()
            .filter(move |&&k| self.dist2(k, p) <= self.near2)
            .map(|&k| &self.edges[k as usize])
    }

    /// The 10 ray bits at `frame`: bit k is set when ray k of [`RAY_BEARINGS_DEG`] meets an
    /// edge.
    pub fn rays(&self, frame: &Frame) -> u16 {
        let segments: [Segment; 10] = std::array::from_fn(|r| self.ray(frame, r));
        let mut bits = 0u16;
        for e in self.near_edges(frame.position()) {
            for (k, ray) in segments.iter().enumerate() {
                if ray.intersects(e) {
                    bits |= 1 << k;
                }
            }
        }
        bits
    }

    /// Ray `r` of a robot at `frame`, from the periphery outwards.
    fn ray(&self, frame: &Frame, r: usize) -> Segment {
        let u = Vec2::new(self.ray_x[r], self.ray_y[r]);
        let (p, u) = (frame.position(), frame.in_world(u));
        Segment::new(p + u * self.radius, p + u * (self.radius + self.range))
    }

    /// The controller's input state at `frame`: x0..x5 proximity, x6 x7 target sector, as the
    /// truth-table index Σ xi·2^i.
    pub fn sense(&self, frame: &Frame) -> u8 {
        fold_rays(self.rays(frame)) | target_sector(frame, self.target) << 6
    }

    /// Applies one motion from `frame`, testing the swept disc against every nearby edge.
    /// The reference for [`Scene::step`].
    pub fn advance(&self, frame: &Frame, motion: Motion) -> Step {
        let (next, path) = self.apply(frame, &self.moves[motion as usize]);
        if self
            .near_edges(frame.position())
            .any(|e| path.dist_to_segment(e) <= self.radius)
        {
            Step::Hit
        } else {
            Step::Moved(next)
        }
    }

    /// One whole step, as [`Scene::sense`] then [`Scene::advance`] would do it, with the
    /// motion chosen by `decide` from the sensed input state; it returns the input, the motion
    /// and what it did. Faster, with the same arithmetic: the near edges are found once for
    /// both; the rays are laid out only when some edge is near, and tested together against
    /// each; and only edges within a robot radius + one step length (+ 1 nm) of the centre get
    /// the exact swept-disc test, since no other can come within a robot radius of a path at
    /// most one step long.
    ///
    /// On an x86-64 processor with AVX2 the same code runs compiled for it, chosen at run time
    /// (the `sim::wide` module); IEEE arithmetic, without fused multiply-adds, gives the same
    /// bits in any vector width, so the answers are the same.
    pub fn step(&self, frame: &Frame, decide: impl FnOnce(u8) -> Motion) -> (u8, Motion, Step) {
        wide::widest(StepKernel {
            scene: self,
            frame,
            decide,
        })
    }

    /// [`Scene::sense`] with [`Scene::step`]'s arithmetic, so with the same answers: the rays
    /// laid out only when the broad phase lists some edge, and tested together against each,
    /// compiled for the widest vector unit. For simulators that sense from one frame and move
    /// from another (the noisy model, whose sensing is shifted).
    pub fn sense_fast(&self, frame: &Frame) -> u8 {
        wide::widest(SenseKernel {
            scene: self,
            frame,
            ranges: None,
        })
    }

    /// [`Scene::sense_fast`] with each IR ray reaching its own `ranges[k]` beyond the
    /// periphery instead of the sensor range (none further than the scene's: its broad phase
    /// finds only the edges within that).
    pub fn sense_fast_with_ranges(&self, frame: &Frame, ranges: &[f64; 10]) -> u8 {
        wide::widest(SenseKernel {
            scene: self,
            frame,
            ranges: Some(ranges),
        })
    }

    /// [`Scene::sense_fast`] as compiled for the baseline processor, its rays reaching
    /// `ranges` if given.
    #[inline(always)]
    pub(crate) fn sense_portable(&self, frame: &Frame, ranges: Option<&[f64; 10]>) -> u8 {
        // the rays' bounding boxes first, as they turn most far edges away without the
        // distance, and without a branch that goes either way; then the distance, as
        // [`Scene::sense`] tests only the edges near
        let p = frame.position();
        let candidates = self.grid.candidates(p);
        let mut rays = 0u16;
        if !candidates.is_empty() {
            let fan = RayFan::new(self, frame, ranges);
            for &k in candidates {
                let prepared = &self.prepared[k as usize];
                let overlap = fan.overlap(prepared) & !settled(rays);
                if overlap != 0 && self.dist2(k, p) <= self.near2 {
                    rays |= fan.crossings(&self.edges[k as usize], prepared, overlap);
                }
            }
        }
        fold_rays(rays) | target_sector(frame, self.target) << 6
    }

    /// [`Scene::advance`] with [`Scene::step`]'s shortcut, so with the same answers: only the
    /// edges within a robot radius + one step length (+ 1 nm) of the centre get the exact
    /// swept-disc test, found from a grid of its own that lists only the edges that can be.
    pub fn advance_fast(&self, frame: &Frame, motion: Motion) -> Step {
        let p = frame.position();
        let (next, path) = self.apply(frame, &self.moves[motion as usize]);
        let hit = self.reach_grid.candidates(p).iter().any(|&k| {
            let d2 = self.dist2(k, p);
            d2 <= self.near2
                && d2 <= self.reach2
                && path.dist_to_segment(&self.edges[k as usize]) <= self.radius
        });
        if hit { Step::Hit } else { Step::Moved(next) }
    }

    /// [`Scene::step`] as compiled for the baseline processor.
    #[inline(always)]
    pub(crate) fn step_portable(
        &self,
        frame: &Frame,
        decide: impl FnOnce(u8) -> Motion,
    ) -> (u8, Motion, Step) {
        const NEAR: usize = 32;
        let p = frame.position();
        // the edges that can meet a ray, and (bit i) which of them the swept disc
        let mut near = [0u32; NEAR];
        let (mut n_near, mut close) = (0, 0u32);
        for &k in self.grid.candidates(p) {
            let d2 = self.dist2(k, p);
            if d2 <= self.near2 {
                if n_near == NEAR {
                    let inputs = self.sense(frame);
                    let motion = decide(inputs);
                    return (inputs, motion, self.advance(frame, motion));
                }
                near[n_near] = k;
                close |= u32::from(d2 <= self.reach2) << n_near;
                n_near += 1;
            }
        }
        let near = &near[..n_near];
        let mut rays = 0u16;
        if !near.is_empty() {
            let fan = RayFan::new(self, frame, None);
            for &k in near {
                let k = k as usize;
                rays |= fan.hits(&self.edges[k], &self.prepared[k], settled(rays));
            }
        }
        let sector = target_sector(frame, self.target);
        let inputs = fold_rays(rays) | sector << 6;
        let motion = decide(inputs);
        let (next, path) = self.apply(frame, &self.moves[motion as usize]);
        let hit = near.iter().enumerate().any(|(i, &k)| {
            close >> i & 1 == 1 && path.dist_to_segment(&self.edges[k as usize]) <= self.radius
        });
        (
            inputs,
            motion,
            if hit { Step::Hit } else { Step::Moved(next) },
        )
    }

    /// The pose after `fraction` (0 to 1) of `motion` from `pose`, along the same exact arc as
    /// a whole step; no collision test (pictures use it to find where a hit touched).
    pub fn pose_after(&self, pose: &Pose, motion: Motion, fraction: f64) -> Pose {
        let (l, r) = motion.wheel_travel();
        let d = self.step_length * fraction;
        self.pose_after_wheels(pose, l * d, r * d)
    }

    /// The pose after the left and right wheels travel `left` and `right` metres from
    /// `pose`, along the exact arc they make (odometry).
    pub fn pose_after_wheels(&self, pose: &Pose, left: f64, right: f64) -> Pose {
        let part = Move::new(left, right, self.radius);
        self.apply(&Frame::new(*pose), &part).0.pose
    }

    /// Where `m` takes the robot from `frame`, and the path of its centre on the way.
    fn apply(&self, frame: &Frame, m: &Move) -> (Frame, SweptPath) {
        let p0 = frame.position();
        let p1 = p0 + frame.in_world(m.shift);
        let next = Frame {
            pose: Pose::new(p1.x, p1.y, turn_angle(frame.pose.heading, m.dtheta)),
            dir: frame.in_world(m.turn),
        };
        let path = match m.kind {
            MoveKind::Point => SweptPath::Point(p0),
            MoveKind::Line => SweptPath::Line(Segment::new(p0, p1)),
            MoveKind::Arc { rho } => SweptPath::Arc(Arc {
                center: p0 + frame.in_world(Vec2::new(0.0, rho)),
                radius: rho.abs(),
                start: p0,
                end: p1,
                ccw: m.dtheta > 0.0,
            }),
        };
        (next, path)
    }
}

/// [`Scene::step_portable`] as a [`Kernel`], for [`wide::widest`] to compile for the widest
/// vector unit.
struct StepKernel<'a, D> {
    scene: &'a Scene,
    frame: &'a Frame,
    decide: D,
}

impl<D: FnOnce(u8) -> Motion> Kernel for StepKernel<'_, D> {
    type Output = (u8, Motion, Step);

    #[inline(always)]
    fn run(self) -> Self::Output {
        self.scene.step_portable(self.frame, self.decide)
    }
}

/// [`Scene::sense_fast`]'s work, for [`wide::widest`].
struct SenseKernel<'a> {
    scene: &'a Scene,
    frame: &'a Frame,
    ranges: Option<&'a [f64; 10]>,
}

impl Kernel for SenseKernel<'_> {
    type Output = u8;

    #[inline(always)]
    fn run(self) -> Self::Output {
        self.scene.sense_portable(self.frame, self.ranges)
    }
}

/// `heading + dtheta` wrapped into [−π, π), for a heading already in it and |dtheta| ≤ π (a
/// step turns at most a radian): a comparison each way instead of a floating-point remainder.
fn turn_angle(heading: f64, dtheta: f64) -> f64 {
    let h = heading + dtheta;
    if h >= PI {
        h - TAU
    } else if h < -PI {
        h + TAU
    } else {
        h
    }
}

/// The path of the robot's centre during one step; the swept disc is every point within a
/// robot radius of it.
enum SweptPath {
    Point(Vec2),
    Line(Segment),
    Arc(Arc),
}

impl SweptPath {
    fn dist_to_segment(&self, e: &Segment) -> f64 {
        match self {
            SweptPath::Point(p) => e.dist_to_point(*p),
            SweptPath::Line(s) => s.dist_to_segment(e),
            SweptPath::Arc(arc) => arc.dist_to_segment(e),
        }
    }
}

/// The 10 rays of one pose laid out for testing them all against one edge at a time: each
/// coordinate of their ends in its own array, so that the bounding-box test runs over all rays
/// together. The test is [`Segment::intersects`]'s arithmetic, operand for operand, so it
/// gives the same answers.
struct RayFan {
    /// Each ray's near end, x and y: `p + u · radius`.
    ax: [f64; 10],
    ay: [f64; 10],
    /// Each ray's far end, x and y: `p + u · (radius + range)`.
    bx: [f64; 10],
    by: [f64; 10],
    /// Each ray's bounding box: min x, max x, min y, max y.
    min_x: [f64; 10],
    max_x: [f64; 10],
    min_y: [f64; 10],
    max_y: [f64; 10],
}

impl RayFan {
    /// The rays of a robot at `frame`: each coordinate as [`Scene::ray`] computes it, each
    /// ray reaching `ranges[k]` beyond the periphery if given, else the sensor range.
    #[inline(always)]
    fn new(scene: &Scene, frame: &Frame, ranges: Option<&[f64; 10]>) -> Self {
        let (p, Vec2 { x: c, y: s }) = (frame.position(), frame.dir);
        let near = scene.radius;
        let far = |r: usize| scene.radius + ranges.map_or(scene.range, |ranges| ranges[r]);
        let (rx, ry) = (&scene.ray_x, &scene.ray_y);
        let (mut ax, mut ay, mut bx, mut by) = ([0.0; 10], [0.0; 10], [0.0; 10], [0.0; 10]);
        for r in 0..10 {
            // the ray's unit vector in the world, as `Frame::in_world` turns it
            let ux = c * rx[r] - s * ry[r];
            let uy = s * rx[r] + c * ry[r];
            (ax[r], ay[r]) = (p.x + ux * near, p.y + uy * near);
            (bx[r], by[r]) = (p.x + ux * far(r), p.y + uy * far(r));
        }
        // each ray's bounding box, as `bounding_box` makes it
        let (mut min_x, mut max_x, mut min_y, mut max_y) =
            ([0.0; 10], [0.0; 10], [0.0; 10], [0.0; 10]);
        for r in 0..10 {
            (min_x[r], max_x[r]) = ordered(ax[r], bx[r]);
            (min_y[r], max_y[r]) = ordered(ay[r], by[r]);
        }
        Self {
            ax,
            ay,
            bx,
            by,
            min_x,
            max_x,
            min_y,
            max_y,
        }
    }

    /// Ray `r` as a segment.
    fn ray(&self, r: usize) -> Segment {
        Segment::new(
            Vec2::new(self.ax[r], self.ay[r]),
            Vec2::new(self.bx[r], self.by[r]),
        )
    }

    /// Bit k set: ray k meets `e` (touching counts), exactly as [`Segment::intersects`]: the
    /// rays whose bounding box meets the edge's are found first ([`RayFan::overlap`]), and
    /// only they get the orientation tests, but for those in `settled` (rays whose proximity
    /// bit is already 1), which are left 0.
    #[inline(always)]
    fn hits(&self, e: &Segment, prepared: &Prepared, settled: u16) -> u16 {
        self.crossings(e, prepared, self.overlap(prepared) & !settled)
    }

    /// Bit k set: ray k's bounding box meets that of the edge `prepared` is of (prepared once
    /// per scene), for all rays at once. No ray meets an edge whose box its own misses.
    #[inline(always)]
    fn overlap(&self, prepared: &Prepared) -> u16 {
        let [e_min_x, e_max_x, e_min_y, e_max_y] = prepared.bbox;
        let mut overlap = 0u16;
        for r in 0..10 {
            let apart = (self.max_x[r] < e_min_x)
                | (e_max_x < self.min_x[r])
                | (self.max_y[r] < e_min_y)
                | (e_max_y < self.min_y[r]);
            overlap |= u16::from(!apart) << r;
        }
        overlap
    }

    /// Bit k set: ray k, one of those in `overlap`, meets `e`, by the orientation tests of
    /// [`Segment::intersects`], operand for operand.
    #[inline(always)]
    fn crossings(&self, e: &Segment, prepared: &Prepared, mut overlap: u16) -> u16 {
        let e_box = prepared.bbox;
        let e_dir = prepared.d;
        let mut bits = 0u16;
        while overlap != 0 {
            let r = overlap.trailing_zeros() as usize;
            overlap &= overlap - 1;
            let ray = self.ray(r);
            let (a, b, dir) = (ray.a, ray.b, ray.b - ray.a);
            let d1 = e_dir.cross(a - e.a);
            let d2 = e_dir.cross(b - e.a);
            let d3 = dir.cross(e.a - a);
            let d4 = dir.cross(e.b - a);
            let opposite = |u: f64, v: f64| (u > 0.0 && v < 0.0) || (u < 0.0 && v > 0.0);
            let meets = (opposite(d1, d2) && opposite(d3, d4))
                || (d1 == 0.0 && within(a, e_box))
                || (d2 == 0.0 && within(b, e_box))
                || (d3 == 0.0 && within(e.a, bounding_box(&ray)))
                || (d4 == 0.0 && within(e.b, bounding_box(&ray)));
            bits |= u16::from(meets) << r;
        }
        bits
    }
}

/// Whether `p` lies in the box `[min x, max x, min y, max y]`.
fn within(p: Vec2, [min_x, max_x, min_y, max_y]: [f64; 4]) -> bool {
    p.x >= min_x && p.x <= max_x && p.y >= min_y && p.y <= max_y
}

/// Min x, max x, min y, max y of a segment. Plain comparisons instead of `f64::min`: the same
/// for the finite coordinates of a scene, and cheaper.
fn bounding_box(s: &Segment) -> [f64; 4] {
    let (min_x, max_x) = ordered(s.a.x, s.b.x);
    let (min_y, max_y) = ordered(s.a.y, s.b.y);
    [min_x, max_x, min_y, max_y]
}

/// The smaller and the larger of `u` and `v`.
fn ordered(u: f64, v: f64) -> (f64, f64) {
    if u < v { (u, v) } else { (v, u) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The grid built cell by cell against every edge: what [`EdgeGrid::new`] builds edge by
    /// edge.
    fn brute_force_grid(edges: &[Segment], near: f64, like: &EdgeGrid) -> Vec<Vec<u32>> {
        let cell = 1.0 / like.inv_cell;
        let reach = near + cell * std::f64::consts::FRAC_1_SQRT_2;
        (0..like.ny)
            .flat_map(|j| (0..like.nx).map(move |i| (i, j)))
            .map(|(i, j)| {
                let q = Vec2::new((i as f64 + 0.5) * cell, (j as f64 + 0.5) * cell);
                (0..edges.len() as u32)
                    .filter(|&k| {
                        let e = &edges[k as usize];
                        Prepared::new(e).dist2(e, q) <= reach * reach
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn edge_grid_lists_what_the_brute_force_grid_lists() {
        use crate::rng::Prng;
        use rand::{RngExt, SeedableRng};
        let mut rng = Prng::seed_from_u64(16);
        for (side, n, near) in [(5.0, 40, 0.425), (60.0, 300, 0.425), (3.0, 20, 2.0)] {
            let mut edges = vec![
                Segment::new(Vec2::new(0.0, 0.0), Vec2::new(side, 0.0)),
                Segment::new(Vec2::new(side, 0.0), Vec2::new(side, side)),
            ];
            for _ in 0..n {
                let a = Vec2::new(rng.random_range(0.0..side), rng.random_range(0.0..side));
                let b = Vec2::new(
                    (a.x + rng.random_range(-1.0..1.0)).clamp(0.0, side),
                    (a.y + rng.random_range(-1.0..1.0)).clamp(0.0, side),
                );
                edges.push(Segment::new(a, b));
            }
            // a point edge too
            edges.push(Segment::new(Vec2::new(1.0, 1.0), Vec2::new(1.0, 1.0)));
            let grid = EdgeGrid::new(&edges, near);
            let cells: Vec<Vec<u32>> = grid
                .spans
                .iter()
                .map(|&(start, len)| grid.indices[start as usize..(start + len) as usize].to_vec())
                .collect();
            assert_eq!(
                cells,
                brute_force_grid(&edges, near, &grid),
                "{side} m, {n} edges"
            );
        }
    }

    /// The frame of the pose at `(x, y)` facing `heading`.
    fn at(x: f64, y: f64, heading: f64) -> Frame {
        Frame::new(Pose::new(x, y, heading))
    }

    /// A 4 × 4 arena with one wall segment at x = 2 from y = 1 to y = 3.
    fn scene() -> Scene {
        let w = 4.0;
        let c = [
            Vec2::new(0.0, 0.0),
            Vec2::new(w, 0.0),
            Vec2::new(w, w),
            Vec2::new(0.0, w),
        ];
        let mut edges: Vec<Segment> = (0..4).map(|i| Segment::new(c[i], c[(i + 1) % 4])).collect();
        edges.push(Segment::new(Vec2::new(2.0, 1.0), Vec2::new(2.0, 3.0)));
        Scene::new(edges, Vec2::new(3.5, 2.0), &ModelParams::default())
    }

    #[test]
    fn rays_see_the_wall_ahead_only_within_range() {
        let s = scene();
        // the front ray reaches 0.125 + 0.30 = 0.425 m from the centre
        let within = at(2.0 - 0.424, 2.0, 0.0);
        assert_eq!(s.rays(&within), 1 << 0);
        assert_eq!(s.sense(&within), 1 << 2); // x2 front; target ahead: sector 0
        let far = at(2.0 - 0.426, 2.0, 0.0);
        assert_eq!(s.rays(&far), 0);
        // closer: the ±36° rays reach it too ((0.125 + 0.3)·cos 36° ≈ 0.344)
        let close = at(2.0 - 0.34, 2.0, 0.0);
        assert_eq!(s.rays(&close), 1 << 0 | 1 << 1 | 1 << 9);
        assert_eq!(fold_rays(s.rays(&close)), 0b01110);
    }

    #[test]
    fn side_and_back_bits_follow_the_heading() {
        let s = scene();
        let p = at(2.0 - 0.3, 2.0, PI / 2.0); // facing up, the wall on the right
        assert_eq!(fold_rays(s.rays(&p)), 1 << 4);
        let p = at(2.0 - 0.3, 2.0, -PI / 2.0); // facing down, the wall on the left
        assert_eq!(fold_rays(s.rays(&p)), 1 << 0);
        let p = at(2.0 - 0.3, 2.0, PI); // facing away
        assert_eq!(fold_rays(s.rays(&p)), 1 << 5);
    }

    #[test]
    fn target_sectors() {
        let t = Vec2::new(1.0, 0.0);
        assert_eq!(target_sector(&at(0.0, 0.0, 0.0), t), 0);
        assert_eq!(target_sector(&at(0.0, 0.0, PI / 2.0), t), 1); // target on the right
        assert_eq!(target_sector(&at(0.0, 0.0, PI), t), 2);
        assert_eq!(target_sector(&at(0.0, 0.0, -PI / 2.0), t), 3);
        // the boundaries, exactly: each sector holds its bearing's lower end, [−45°, 45°) front
        let east = at(0.0, 0.0, 0.0);
        let at = |x: f64, y: f64| target_sector(&east, Vec2::new(x, y));
        assert_eq!(at(1.0, 1.0), 0, "bearing −45°");
        assert_eq!(at(1.0, -1.0), 1, "bearing 45°");
        assert_eq!(at(-1.0, -1.0), 2, "bearing 135°");
        assert_eq!(at(-1.0, 1.0), 3, "bearing −135°");
        assert_eq!(at(-1.0, 0.0), 2, "bearing 180°");
    }

    #[test]
    fn driving_at_a_wall_hits_on_the_computed_step() {
        let s = scene();
        // from x = 1.0 the disc edge is 0.875 m from the wall: 17 steps of 5 cm leave 0.025 m,
        // the 18th would overlap
        let mut pose = at(1.0, 2.0, 0.0);
        let mut steps = 0;
        loop {
            steps += 1;
            match s.advance(&pose, Motion::Forward) {
                Step::Moved(p) => pose = p,
                Step::Hit => break,
            }
            assert!(steps < 100);
        }
        assert_eq!(steps, 18);
        assert!((pose.pose.x - 1.85).abs() < 1e-9);
    }

    #[test]
    fn a_weak_wheel_turns_a_forward_step_towards_its_side() {
        let (s, from) = (scene(), at(1.0, 2.0, 0.0));
        let moved = |s: &Scene| match s.advance(&from, Motion::Forward) {
            Step::Moved(f) => f.pose,
            Step::Hit => panic!("nothing is in the way"),
        };
        assert_eq!(moved(&scene().with_wheel_gains([1.0; 2])), moved(&s));
        // the left wheel travels 3.5 cm, the right 5: an arc to the left, as odometry has it
        let weak = moved(&scene().with_wheel_gains([0.7, 1.0]));
        assert_eq!(weak, s.pose_after_wheels(&from.pose, 0.7 * 0.05, 0.05));
        assert!(weak.heading > 0.0 && weak.x < moved(&s).x);
    }

    #[test]
    fn a_thin_wall_cannot_be_tunnelled() {
        let model = ModelParams {
            step_length: 0.2,
            ..Default::default()
        };
        let wall = Segment::new(Vec2::new(1.0, 0.0), Vec2::new(1.0, 2.0));
        let s = Scene::new(vec![wall], Vec2::new(3.0, 1.0), &model);
        // centre 0.9 from the wall line... start 0.13 left of it: any forward step sweeps through
        let p = at(1.0 - 0.13, 1.0, 0.0);
        assert_eq!(s.advance(&p, Motion::Forward), Step::Hit);
        assert_eq!(s.advance(&p, Motion::ForwardLeft), Step::Hit);
    }

    #[test]
    fn rotation_in_place_never_moves_the_centre() {
        let s = scene();
        let mut pose = at(1.0, 2.0, 0.3);
        for k in 0..100 {
            let m = if k % 3 == 0 {
                Motion::RotationLeft
            } else {
                Motion::RotationRight
            };
            match s.advance(&pose, m) {
                Step::Moved(p) => {
                    assert_eq!((p.pose.x, p.pose.y), (1.0, 2.0));
                    pose = p;
                }
                Step::Hit => panic!("rotation hit"),
            }
        }
        // a quarter turn per 0.025/0.125 = 0.2 rad per step, clockwise for Rotation-Right
        let Step::Moved(p) = s.advance(&at(1.0, 2.0, 0.0), Motion::RotationRight) else {
            panic!()
        };
        assert!((p.pose.heading + 0.2).abs() < 1e-12);
    }

    #[test]
    fn backward_left_undoes_forward_left() {
        let s = scene();
        for (fwd, back) in [
            (Motion::ForwardLeft, Motion::BackwardLeft),
            (Motion::ForwardRight, Motion::BackwardRight),
            (Motion::Forward, Motion::Backward),
        ] {
            let p0 = at(1.0, 1.5, 0.7);
            let Step::Moved(p1) = s.advance(&p0, fwd) else {
                panic!()
            };
            assert!(p1.position().dist(p0.position()) > 0.02);
            let Step::Moved(p2) = s.advance(&p1, back) else {
                panic!()
            };
            assert!(p2.position().dist(p0.position()) < 1e-12, "{fwd:?}");
            assert!((p2.pose.heading - p0.pose.heading).abs() < 1e-12);
        }
    }

    /// The built-in `concave` world for a robot of `model`.
    fn concave(model: &ModelParams) -> crate::sim::world::World {
        crate::sim::world::World::builtin("concave", model)
            .unwrap()
            .unwrap()
    }

    #[test]
    fn fast_step_matches_sense_then_advance() {
        use crate::rng::Prng;
        use rand::{RngExt, SeedableRng};
        let model = ModelParams::default();
        let world = concave(&model);
        let s = Scene::new(world.edges(), world.target, &model);
        let mut rng = Prng::seed_from_u64(9);
        let mut hits = 0;
        for _ in 0..20_000 {
            let pose = at(
                rng.random_range(0.0..world.width),
                rng.random_range(0.0..world.height),
                rng.random_range(-PI..PI),
            );
            if world.inside_obstacle(pose.position()) {
                continue;
            }
            let motion = Motion::from_code(rng.random_range(0..8));
            let (inputs, m, step) = s.step(&pose, |_| motion);
            assert_eq!((inputs, m), (s.sense(&pose), motion));
            assert_eq!(step, s.advance(&pose, motion), "{pose:?} {motion:?}");
            hits += (step == Step::Hit) as u32;
        }
        assert!(hits > 500, "the sample must include hits: {hits}");
    }

    /// Whether the fast step, and the fast sense and advance, agree with the reference (sense,
    /// then advance) at `frame`, for every motion.
    /// Both builds of the step and of the sense are checked: the one this processor runs (AVX2
    /// where it has it) and the baseline one.
    fn step_agrees(s: &Scene, frame: &Frame) -> bool {
        let inputs = s.sense(frame);
        inputs == s.sense_fast(frame)
            && inputs == s.sense_portable(frame, None)
            && inputs == s.sense_fast_with_ranges(frame, &[s.range; 10])
            && Motion::ALL.iter().all(|&motion| {
                let reference = (inputs, motion, s.advance(frame, motion));
                s.step(frame, |_| motion) == reference
                    && s.step_portable(frame, |_| motion) == reference
                    && s.advance_fast(frame, motion) == reference.2
            })
    }

    /// Poses that put the geometry's boundaries exactly where the tests decide: a ray's far
    /// end (the sensor range) or near end (the periphery) on a point of an edge or on its end,
    /// and the robot's disc touching an edge or an edge's end.
    fn boundary_frames(s: &Scene, rng: &mut crate::rng::Prng) -> Vec<Frame> {
        use rand::RngExt;
        let mut frames = Vec::new();
        for e in s.edges() {
            for _ in 0..40 {
                let t = [0.0, 1.0, rng.random_range(0.0..1.0)][rng.random_range(0..3)];
                let q = e.a + (e.b - e.a) * t;
                let heading = rng.random_range(-PI..PI);
                let dir = Vec2::from_angle(heading);
                let frame = Frame {
                    pose: Pose::new(0.0, 0.0, heading),
                    dir,
                };
                let r = rng.random_range(0..10);
                let u = frame.in_world(Vec2::new(s.ray_x[r], s.ray_y[r]));
                let reach = [s.radius + s.range, s.radius][rng.random_range(0..2)];
                // the ray's end on q, or the disc touching q from a random side
                let p = if rng.random_range(0..2) == 0 {
                    q - u * reach
                } else {
                    q - Vec2::from_angle(rng.random_range(-PI..PI)) * s.radius
                };
                frames.push(Frame {
                    pose: Pose::new(p.x, p.y, heading),
                    dir,
                });
            }
        }
        frames
    }

    #[test]
    fn fast_step_matches_the_reference_on_random_and_boundary_poses() {
        use crate::rng::Prng;
        use rand::{RngExt, SeedableRng};
        let model = ModelParams::default();
        let mut rng = Prng::seed_from_u64(16);
        let (mut random, mut boundary) = (0, 0);
        for group in crate::sim::world::GROUPS {
            for (name, _) in group.worlds {
                let world = crate::sim::world::World::builtin(name, &model)
                    .unwrap()
                    .unwrap();
                let s = Scene::new(world.edges(), world.target, &model);
                for _ in 0..12_000 {
                    let frame = at(
                        rng.random_range(-0.5..world.width + 0.5),
                        rng.random_range(-0.5..world.height + 0.5),
                        rng.random_range(-PI..PI),
                    );
                    assert!(step_agrees(&s, &frame), "{name}: {frame:?}");
                    random += 1;
                }
                for frame in boundary_frames(&s, &mut rng) {
                    assert!(step_agrees(&s, &frame), "{name}: {frame:?}");
                    boundary += 1;
                }
            }
        }
        assert!(random >= 100_000, "{random} random poses");
        assert!(boundary >= 10_000, "{boundary} boundary poses");
    }

    /// Rays of their own ranges (training noise's IR error) sense what each ray, as long as
    /// its range, meets among the edges within the scene's reach (as [`Scene::sense`] has
    /// them), also where a ray's far end lies on an edge: the rays' boxes tested before the
    /// distance leave out no edge a ray meets, and count none the reference leaves out.
    #[test]
    fn rays_of_their_own_ranges_sense_what_they_meet() {
        use crate::rng::Prng;
        use rand::{RngExt, SeedableRng};
        let model = ModelParams::default();
        let world = concave(&model);
        let longest = ModelParams {
            sensor_range: model.sensor_range * 1.3,
            ..model
        };
        let s = Scene::new(world.edges(), world.target, &longest);
        let brute_force = |frame: &Frame, ranges: &[f64; 10]| {
            let rays = (0..10).fold(0u16, |bits, r| {
                let u = frame.in_world(Vec2::new(s.ray_x[r], s.ray_y[r]));
                let p = frame.position();
                let ray = Segment::new(p + u * s.radius, p + u * (s.radius + ranges[r]));
                let meets = s.near_edges(p).any(|e| ray.intersects(e));
                bits | u16::from(meets) << r
            });
            fold_rays(rays) | target_sector(frame, s.target) << 6
        };
        let mut rng = Prng::seed_from_u64(23);
        let mut frames: Vec<Frame> = (0..20_000)
            .map(|_| {
                at(
                    rng.random_range(0.0..world.width),
                    rng.random_range(0.0..world.height),
                    rng.random_range(-PI..PI),
                )
            })
            .collect();
        frames.extend(boundary_frames(&s, &mut rng));
        let mut sensed = 0;
        for frame in frames {
            let ranges = [0; 10].map(|_| model.sensor_range * rng.random_range(0.7..1.3));
            // a ray's far end on an edge's point, for the boundary frames' ray lengths
            for ranges in [ranges, [s.range; 10], [model.sensor_range * 0.7; 10]] {
                let inputs = s.sense_fast_with_ranges(&frame, &ranges);
                assert_eq!(inputs, brute_force(&frame, &ranges), "{frame:?} {ranges:?}");
                assert_eq!(inputs, s.sense_portable(&frame, Some(&ranges)));
                sensed += u32::from(inputs & 0x3f != 0);
            }
        }
        assert!(sensed > 5_000, "the sample must sense obstacles: {sensed}");
    }

    #[test]
    fn partial_steps_end_where_the_motion_does() {
        let s = scene();
        let p = Pose::new(1.0, 1.0, 0.3);
        for m in Motion::ALL {
            let Step::Moved(whole) = s.advance(&Frame::new(p), m) else {
                panic!()
            };
            assert_eq!(s.pose_after(&p, m, 1.0), whole.pose, "{m:?}");
            assert_eq!(s.pose_after(&p, m, 0.0).position(), p.position());
        }
        let half = s.pose_after(&p, Motion::Forward, 0.5);
        assert!((half.x - (1.0 + 0.025 * 0.3f64.cos())).abs() < 1e-12);
    }

    #[test]
    fn forward_left_pivots_about_the_left_wheel() {
        let s = scene();
        let p0 = at(1.0, 1.0, 0.0);
        let Step::Moved(p1) = s.advance(&p0, Motion::ForwardLeft) else {
            panic!()
        };
        // the left wheel sits at (1.0, 1.125); the centre stays 0.125 m from it
        let wheel = Vec2::new(1.0, 1.125);
        assert!((p1.position().dist(wheel) - 0.125).abs() < 1e-12);
        assert!((p1.pose.heading - 0.2).abs() < 1e-12);
    }
}
