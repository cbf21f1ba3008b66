//! The 8 motions of the paper's Fig. 7 and how a step applies each: the wheels' travel, the
//! exact differential-drive arc it makes, and the path the robot's centre sweeps.

use std::f64::consts::{PI, TAU};

use crate::sim::geom::{Arc, Segment, Vec2};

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

/// One motion as a step applies it, computed once from the model (SPEC §2).
#[derive(Debug, Clone, Copy)]
pub(super) struct Move {
    /// Heading change, radians counter-clockwise: (r − l) / (2 · robot radius).
    pub(super) dtheta: f64,
    /// (cos, sin) of `dtheta`: the rotation of the heading vector.
    pub(super) turn: Vec2,
    /// The centre's displacement in the robot's frame at the start (x ahead, y to the left):
    /// the chord of the exact arc, `(ds, 0)` when straight, zero when turning in place.
    pub(super) shift: Vec2,
    /// The centre's path.
    pub(super) kind: MoveKind,
}

/// The shape of a motion's path.
#[derive(Debug, Clone, Copy)]
pub(super) enum MoveKind {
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
    pub(super) fn new(l: f64, r: f64, radius: f64) -> Self {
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
pub(super) fn moves(step_length: f64, radius: f64, [left, right]: [f64; 2]) -> [Move; 8] {
    Motion::ALL.map(|m| {
        let (l, r) = m.wheel_travel();
        Move::new(l * left * step_length, r * right * step_length, radius)
    })
}

/// `heading + dtheta` wrapped into [−π, π), for a heading already in it and |dtheta| ≤ π (a
/// step turns at most a radian): a comparison each way instead of a floating-point remainder.
pub(super) fn turn_angle(heading: f64, dtheta: f64) -> f64 {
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
pub(super) enum SweptPath {
    Point(Vec2),
    Line(Segment),
    Arc(Arc),
}

impl SweptPath {
    pub(super) fn dist_to_segment(&self, e: &Segment) -> f64 {
        match self {
            SweptPath::Point(p) => e.dist_to_point(*p),
            SweptPath::Line(s) => s.dist_to_segment(e),
            SweptPath::Arc(arc) => arc.dist_to_segment(e),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::{at, scene};
    use super::super::{Frame, Pose, Scene, Step};
    use super::*;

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
