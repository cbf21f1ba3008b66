//! Lattice worlds (beyond the paper): square obstacles on a jittered square lattice, with the
//! start, the target and the 64 new positions at the lattice's free corners. They are made to
//! measure how the cost of a step grows with the world (`gatebot bench`): any number of
//! obstacles in any arena, built in time linear in the obstacles, the same for the same seed.
//!
//! The arena is a square of side `side`, cut into `k × k` cells, `k = ⌈√obstacles⌉`; each of
//! `obstacles` cells (the others chosen at random) holds a square of side a quarter of the
//! cell's (at most 0.4 m), turned at random, its centre moved at most 15% of a cell from the
//! cell's centre. A corner shared by four cells is then at least 17% of a cell from every
//! obstacle, so the robot stands there freely when the cells are wider than about 1 m.
//! Lattice worlds are not checked against the worlds' rules (`sim::rules`); they need not be
//! trainable, only drivable.

use rand::{RngExt, SeedableRng};

use crate::rng::Prng;
use crate::sim::geom::Vec2;
use crate::sim::robot::Pose;
use crate::sim::world::{RESTARTS, World};

/// The lattice world of `obstacles` square obstacles in a `side` × `side` arena, drawn from
/// `seed`: the start at the free corner nearest the lower left, the target at the free corner
/// nearest the centre, the 64 new positions at other free corners (each corner used again, with
/// another heading, when there are fewer than 64). `None` when the lattice has no free corner
/// besides the target's (fewer than 3 × 3 cells: fewer than 5 obstacles).
pub fn lattice(obstacles: usize, side: f64, seed: u64) -> Option<World> {
    let k = (obstacles as f64).sqrt().ceil().max(1.0) as usize;
    let k = if k * k < obstacles { k + 1 } else { k };
    if k < 3 {
        return None;
    }
    let cell = side / k as f64;
    let mut rng = Prng::seed_from_u64(seed);
    // which cells hold an obstacle: all but k² − obstacles drawn at random
    let mut full = vec![true; k * k];
    let mut empty = k * k - obstacles;
    while empty > 0 {
        let c = rng.random_range(0..k * k);
        if full[c] {
            full[c] = false;
            empty -= 1;
        }
    }
    let size = (0.25 * cell).min(0.4);
    let mut polygons = Vec::with_capacity(obstacles);
    for (c, _) in full.iter().enumerate().filter(|(_, f)| **f) {
        let (i, j) = ((c % k) as f64, (c / k) as f64);
        let jitter = |rng: &mut Prng| (rng.random::<f64>() - 0.5) * 0.3 * cell;
        let centre = Vec2::new(
            (i + 0.5) * cell + jitter(&mut rng),
            (j + 0.5) * cell + jitter(&mut rng),
        );
        let turn = Vec2::from_angle(rng.random::<f64>() * std::f64::consts::FRAC_PI_2);
        let half = size / 2.0;
        // counter-clockwise: the corners (±1, ±1) turned by `turn`
        let corner = |sx: f64, sy: f64| {
            let (x, y) = (sx * half, sy * half);
            centre + Vec2::new(x * turn.x - y * turn.y, x * turn.y + y * turn.x)
        };
        polygons.push(vec![
            corner(-1.0, -1.0),
            corner(1.0, -1.0),
            corner(1.0, 1.0),
            corner(-1.0, 1.0),
        ]);
    }
    // the corners shared by four cells, 1..k on each axis
    let at = |i: usize, j: usize| Vec2::new(i as f64 * cell, j as f64 * cell);
    let middle = k / 2;
    let target = at(middle, middle);
    let free: Vec<Vec2> = (1..k)
        .flat_map(|j| (1..k).map(move |i| (i, j)))
        .filter(|&ij| ij != (middle, middle))
        .map(|(i, j)| at(i, j))
        .collect();
    let first = *free.first()?;
    let start = Pose::new(first.x, first.y, (target - first).angle());
    let restarts = (0..RESTARTS)
        .map(|_| {
            let p = free[rng.random_range(0..free.len())];
            Pose::new(
                p.x,
                p.y,
                (rng.random::<f64>() - 0.5) * 2.0 * std::f64::consts::PI,
            )
        })
        .collect();
    Some(World {
        name: format!("lattice-{obstacles}"),
        width: side,
        height: side,
        start,
        target,
        obstacles: polygons,
        restarts: Some(restarts),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::params::ModelParams;

    #[test]
    fn lattice_worlds_are_valid_and_the_same_for_a_seed() {
        let model = ModelParams::default();
        for (obstacles, side) in [(5, 4.0), (10, 5.0), (100, 16.0), (30, 50.0)] {
            let world = lattice(obstacles, side, 7).unwrap();
            assert_eq!(world.obstacles.len(), obstacles);
            assert_eq!(world, lattice(obstacles, side, 7).unwrap());
            // the world file of it reads back as a valid world, with the same obstacles
            let back = World::from_toml(&world.to_toml("lattice"), "lattice", &model)
                .unwrap_or_else(|e| panic!("{obstacles} in {side} m: {e}"));
            assert_eq!(back.obstacles.len(), obstacles);
            let clear = model.robot_radius() + model.restart_clearance;
            for pose in world.restarts.iter().flatten().chain([&world.start]) {
                assert!(world.clearance(pose.position()) >= clear, "{pose:?}");
                assert!(!world.inside_obstacle(pose.position()));
            }
            assert!(world.clearance(world.target) > model.robot_radius());
        }
    }

    #[test]
    fn a_lattice_needs_three_cells_a_side() {
        assert!(lattice(4, 5.0, 0).is_none());
        assert!(lattice(5, 5.0, 0).is_some());
    }
}
