//! How the trajectory figure maps the world to pixels: metres scaled, y up in the world and
//! down on the canvas.

use gatebot_core::sim::geom::Vec2;
use gatebot_core::sim::robot::Pose;

use crate::canvas::Point;

/// How world metres map to canvas pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Pixels per metre.
    pub scale: f64,
    /// The pixel of the world's origin (the arena's lower-left corner).
    pub origin: Point,
}

impl Frame {
    /// The pixel of world point `p`.
    pub fn to_px(&self, p: Vec2) -> Point {
        (
            self.origin.0 + p.x * self.scale,
            self.origin.1 - p.y * self.scale,
        )
    }

    /// The world point of pixel `p`.
    pub fn to_world(&self, p: Point) -> Vec2 {
        Vec2::new(
            (p.0 - self.origin.0) / self.scale,
            (self.origin.1 - p.1) / self.scale,
        )
    }

    /// The end of a heading tick of `len` pixels from the pixel of `pose`.
    pub fn heading_tip(&self, pose: &Pose, len: f64) -> Point {
        let c = self.to_px(pose.position());
        (
            c.0 + pose.heading.cos() * len,
            c.1 - pose.heading.sin() * len,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_round_trips() {
        let f = Frame {
            scale: 100.0,
            origin: (10.0, 510.0),
        };
        let p = f.to_px(Vec2::new(1.0, 2.0));
        assert_eq!(p, (110.0, 310.0));
        let q = f.to_world(p);
        assert!((q.x - 1.0).abs() < 1e-12 && (q.y - 2.0).abs() < 1e-12);
    }
}
