//! The fast step: [`Scene::step`] and the fast sense and advance, with the reference's
//! answers from the broad phase shared and the rays tested together (the ray fan), compiled
//! for the widest vector unit.

use crate::sim::wide::{self, Kernel};

use super::fan::RayFan;
use super::motion::Motion;
use super::pose::Frame;
use super::scene::{Scene, Step};
use super::sensing::{fold_rays, settled, target_sector};

impl Scene {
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

#[cfg(test)]
mod tests {
    use super::super::Pose;
    use super::super::fixtures::at;
    use super::*;
    use crate::sim::geom::{Segment, Vec2};
    use crate::sim::params::ModelParams;
    use std::f64::consts::PI;

    /// The built-in `concave` world for a robot of `model`.
    fn concave(model: &ModelParams) -> crate::sim::world::World {
        crate::sim::world::World::builtin("concave", model).unwrap()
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
                let world = crate::sim::world::World::builtin(name, &model).unwrap();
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
}
