//! A world made ready for simulation: its edges with the robot's geometry, and the reference
//! step, plain and exact: the rays tested against the edges near, a motion's swept disc
//! against the same.

use crate::sim::geom::{Arc, Segment, Vec2};
use crate::sim::params::ModelParams;

use super::grid::{EdgeGrid, Prepared};
use super::motion::{Motion, Move, MoveKind, SweptPath, moves, turn_angle};
use super::pose::{Frame, Pose};
use super::sensing::{RAY_BEARINGS_DEG, fold_rays, target_sector};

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
    pub(super) edges: Vec<Segment>,
    pub(super) target: Vec2,
    pub(super) radius: f64,
    pub(super) range: f64,
    step_length: f64,
    /// Each ray's unit direction in the robot's frame (x ahead, y to the left): x, then y.
    pub(super) ray_x: [f64; 10],
    pub(super) ray_y: [f64; 10],
    /// Each motion, by code, as a whole step applies it.
    pub(super) moves: [Move; 8],
    /// The wheels' gains, left and right: the share of a motion's travel each turns (1 and 1
    /// unless [`Scene::with_wheel_gains`]).
    wheel_gains: [f64; 2],
    /// Each edge as the near-edge filter and the ray tests read it, by edge index.
    pub(super) prepared: Vec<Prepared>,
    /// The square of the centre distance within which an edge can matter to one step's
    /// sensing or motion.
    pub(super) near2: f64,
    /// The square of the centre distance within which an edge can come within a robot radius
    /// of a path at most one step long: a robot radius + one step length (+ 1 nm).
    pub(super) reach2: f64,
    pub(super) grid: EdgeGrid,
    /// The broad phase of [`Scene::advance_fast`]: the edges within `reach` of each cell, a
    /// few of `grid`'s.
    pub(super) reach_grid: EdgeGrid,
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
    pub(super) fn dist2(&self, k: u32, p: Vec2) -> f64 {
        self.prepared[k as usize].dist2(&self.edges[k as usize], p)
    }

    /// The edges close enough to `p` to meet a ray or the swept disc of one step.
    pub(super) fn near_edges(&self, p: Vec2) -> impl Iterator<Item = &Segment> + '_ {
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
    pub(super) fn apply(&self, frame: &Frame, m: &Move) -> (Frame, SweptPath) {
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

#[cfg(test)]
mod tests {
    use super::super::fixtures::{at, scene};
    use super::*;
    use std::f64::consts::PI;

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
}
