//! The robot's pose (centre and heading angle) and its [`Frame`], the pose with the heading's
//! unit vector that the simulator carries from step to step.

use std::f64::consts::PI;

use crate::sim::geom::{Vec2, wrap_angle};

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
    pub(super) fn in_world(&self, v: Vec2) -> Vec2 {
        let Vec2 { x: c, y: s } = self.dir;
        Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
    }
}
