//! What the robot senses (SPEC §2): the bearings of its 10 IR rays, their fold into the 6
//! proximity variables, and the target's 90° sector.

use crate::sim::geom::Vec2;

use super::pose::Frame;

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
pub(super) fn settled(rays: u16) -> u16 {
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

#[cfg(test)]
mod tests {
    use super::super::fixtures::at;
    use super::*;
    use std::f64::consts::PI;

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
}
