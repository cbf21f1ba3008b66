//! The 10 rays of one pose laid out for the fast step: all tested together against one edge
//! at a time, with [`Segment::intersects`]'s arithmetic.

use crate::sim::geom::{Segment, Vec2};

use super::grid::{Prepared, bounding_box, ordered};
use super::pose::Frame;
use super::scene::Scene;

/// The 10 rays of one pose laid out for testing them all against one edge at a time: each
/// coordinate of their ends in its own array, so that the bounding-box test runs over all rays
/// together. The test is [`Segment::intersects`]'s arithmetic, operand for operand, so it
/// gives the same answers.
pub(super) struct RayFan {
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
    pub(super) fn new(scene: &Scene, frame: &Frame, ranges: Option<&[f64; 10]>) -> Self {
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
    pub(super) fn hits(&self, e: &Segment, prepared: &Prepared, settled: u16) -> u16 {
        self.crossings(e, prepared, self.overlap(prepared) & !settled)
    }

    /// Bit k set: ray k's bounding box meets that of the edge `prepared` is of (prepared once
    /// per scene), for all rays at once. No ray meets an edge whose box its own misses.
    #[inline(always)]
    pub(super) fn overlap(&self, prepared: &Prepared) -> u16 {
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
    pub(super) fn crossings(&self, e: &Segment, prepared: &Prepared, mut overlap: u16) -> u16 {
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
