//! The wheel encoders as a real robot's: each counts its wheel's travel with a scale error of
//! its own, drawn per leg (a wheel not quite the radius it was calibrated to), noise on every
//! count, and slip — at a bump the wheels spin on against the obstacle for part of the motion
//! before the bumpers stop the motors, and the encoders count that travel too. The errors are
//! drawn from a stream of their own, so the robot's motion and its sensors are the same bits
//! whatever the encoders count.

use gatebot_core::rng::{Prng, normal};

use crate::params::RealityParams;

/// The two encoders during one leg.
pub(crate) struct Encoders {
    rng: Prng,
    /// Each encoder's scale this leg: the travel it counts per metre its wheel turns.
    scale: [f64; 2],
    /// The travel each wheel turned in the motion so far, m.
    turned: [f64; 2],
}

impl Encoders {
    /// The encoders of a leg, their scales drawn from `rng`.
    pub(crate) fn new(mut rng: Prng, params: &RealityParams) -> Self {
        let scale = [0; 2].map(|_| 1.0 + normal(&mut rng) * params.encoder_scale_sd);
        Self {
            rng,
            scale,
            turned: [0.0; 2],
        }
    }

    /// A motion starts: nothing turned yet.
    pub(crate) fn start_motion(&mut self) {
        self.turned = [0.0; 2];
    }

    /// Wheel `w` turned `travel` metres.
    pub(crate) fn turn(&mut self, w: usize, travel: f64) {
        self.turned[w] += travel;
    }

    /// The motion ended on a bump, `unturned` (left, right, m) of its commanded travel left:
    /// the wheels spin `slip` of it against the obstacle.
    pub(crate) fn slip(&mut self, unturned: [f64; 2], slip: f64) {
        for (w, travel) in unturned.into_iter().enumerate() {
            self.turned[w] += travel * slip;
        }
    }

    /// What the encoders count for the motion, m, left and right: the travel turned, scaled,
    /// with the noise of this count.
    pub(crate) fn counted(&mut self, params: &RealityParams) -> [f64; 2] {
        [0, 1].map(|w| {
            let noise = 1.0 + normal(&mut self.rng) * params.encoder_noise_sd;
            self.turned[w] * self.scale[w] * noise
        })
    }
}
