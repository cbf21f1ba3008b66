//! What the robot's tests share: a frame at a pose, and a small arena with one wall.

use crate::sim::geom::{Segment, Vec2};
use crate::sim::params::ModelParams;

use super::pose::{Frame, Pose};
use super::scene::Scene;

/// The frame of the pose at `(x, y)` facing `heading`.
pub(super) fn at(x: f64, y: f64, heading: f64) -> Frame {
    Frame::new(Pose::new(x, y, heading))
}

/// A 4 × 4 arena with one wall segment at x = 2 from y = 1 to y = 3.
pub(super) fn scene() -> Scene {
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
