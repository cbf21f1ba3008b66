//! The `[reality]` table: how the stand-in for the real world differs from the exact
//! simulator, every number with its default and where it comes from. The noise level scales
//! every random difference at once: 0 is the same physics with none, 1 the default
//! "realistic" envelope, 2 double.
//!
//! Where the defaults come from: the robot's size, sensor range and step are the paper's (§2:
//! a 25 cm disc, IR bits for "less than 30 cm", 4 target sectors) through `ModelParams`; its
//! speed, 0.2 m/s, is a small research robot's cruising speed (the Khepera IV's top speed is
//! about 20 cm/s); the rest are estimates, not measured on a robot: the project has no data of
//! the paper's robot, so each noise figure is a plausible size for its kind (a few per cent on
//! gains and commands, 10% on IR thresholds, which differ from sensor to sensor on real IR
//! rings, a few degrees on a camera's bearing, a few centimetres on obstacles placed by hand).
//! They are the envelope to test against, to be replaced by figures measured on a robot.

use gatebot_core::error::FieldError;
use gatebot_core::learn::params::{ConfigError, config_toml_error};
use serde::{Deserialize, Serialize};

/// How reality differs from the exact model. Lengths in metres, times in seconds, angles in
/// degrees; a `*_sd` is a standard deviation at noise level 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RealityParams {
    /// Physics steps a second (rapier's integration rate; its default): at 60 Hz a robot at
    /// 0.2 m/s moves 3.3 mm a step, fine against its 25 cm body and 30 cm sensors, and the
    /// wheels' lag spans 3 steps. 100 Hz costs 5/3 as much (rapier's step is three quarters of
    /// reality's time) for about the same transfer; 60 Hz keeps an episode of 64 legs near
    /// half a second.
    pub physics_hz: f64,
    /// How long one motion of the controller is held, s: the robot senses and decides once a
    /// period. With the model's 5 cm step this makes 0.2 m/s (see the module's note).
    pub control_period: f64,
    /// Time constant of the wheels' speed following a command, s: the motors and the body's
    /// inertia, so that the robot carries momentum into the next motion.
    pub motor_time_constant: f64,
    /// Physics steps between a command and the motors starting to follow it: the controller's
    /// latency.
    pub motor_delay_steps: u32,
    /// Mass of the robot, kg: an estimate for a 25 cm robot carrying a PC board and two
    /// transputer boards (paper §2). The wheels set the body's speed, so it matters only in
    /// contact.
    pub mass: f64,
    /// Per wheel and per leg: relative error of the wheel's gain (a wheel slightly smaller or a
    /// motor slightly weaker than the other).
    pub wheel_gain_sd: f64,
    /// Per wheel and per motion: relative noise on the commanded speed.
    pub command_sd: f64,
    /// Half-angle of each IR sensor's cone, degrees (rays cast at its edges and centre).
    pub ir_cone_deg: f64,
    /// Rays cast across each IR cone.
    pub ir_rays: u32,
    /// Per sensor and per leg: relative error of the distance at which its bit switches (so
    /// "< 30 cm" holds only roughly, and differently for each sensor).
    pub ir_threshold_sd: f64,
    /// Per reading: relative noise on the distance an IR sensor measures.
    pub ir_reading_sd: f64,
    /// Per reading: chance that an IR sensor misses an obstacle it should see.
    pub ir_miss: f64,
    /// Per reading: noise on the target's bearing the camera sees, degrees.
    pub camera_sd_deg: f64,
    /// Per obstacle and per leg: noise on its position, m.
    pub obstacle_shift_sd: f64,
    /// Per obstacle and per leg: noise on its orientation about its centre, degrees.
    pub obstacle_turn_sd_deg: f64,
    /// Per wheel and per leg: relative error of its encoder's scale (the travel counted per
    /// metre turned). With the noise below, the dead reckoning ends a leg a median 3.5–5 cm
    /// from the true pose (on-line seeds 2 and 3 in `concave`, from a generalist; legs of
    /// about 6 m), which chose 0.002 over 0.001 (2 cm) and 0.005 (7–10 cm).
    pub encoder_scale_sd: f64,
    /// Per wheel and per motion: relative noise on the travel its encoder counts.
    pub encoder_noise_sd: f64,
    /// At a bump, the share of the motion's remaining commanded travel the wheels spin on
    /// against the obstacle before the bumpers stop the motors, which the encoders count
    /// (0..=1; the body does not move).
    pub wheel_slip: f64,
}

impl Default for RealityParams {
    fn default() -> Self {
        Self {
            physics_hz: 60.0,
            control_period: 0.25,
            motor_time_constant: 0.05,
            motor_delay_steps: 1,
            mass: 2.0,
            wheel_gain_sd: 0.03,
            command_sd: 0.05,
            ir_cone_deg: 10.0,
            ir_rays: 3,
            ir_threshold_sd: 0.1,
            ir_reading_sd: 0.05,
            ir_miss: 0.02,
            camera_sd_deg: 3.0,
            obstacle_shift_sd: 0.02,
            obstacle_turn_sd_deg: 2.0,
            encoder_scale_sd: 0.002,
            encoder_noise_sd: 0.01,
            wheel_slip: 0.5,
        }
    }
}

impl RealityParams {
    /// These parameters with every random difference scaled by `level` (0: none).
    pub fn at_noise(self, level: f64) -> Self {
        Self {
            wheel_gain_sd: self.wheel_gain_sd * level,
            command_sd: self.command_sd * level,
            ir_threshold_sd: self.ir_threshold_sd * level,
            ir_reading_sd: self.ir_reading_sd * level,
            ir_miss: (self.ir_miss * level).min(1.0),
            camera_sd_deg: self.camera_sd_deg * level,
            obstacle_shift_sd: self.obstacle_shift_sd * level,
            obstacle_turn_sd_deg: self.obstacle_turn_sd_deg * level,
            encoder_scale_sd: self.encoder_scale_sd * level,
            encoder_noise_sd: self.encoder_noise_sd * level,
            wheel_slip: (self.wheel_slip * level).min(1.0),
            ..self
        }
    }

    /// Physics steps in one control period (at least one): the period, rounded to whole
    /// physics steps.
    pub fn steps_per_motion(&self) -> u32 {
        ((self.control_period * self.physics_hz).round() as u32).max(1)
    }
}

/// A run configuration's text as reality reads it: its `[reality]` table alone (the core
/// reads the rest).
#[derive(Deserialize)]
struct ConfigText {
    #[serde(default)]
    reality: RealityParams,
}

impl RealityParams {
    /// The `[reality]` table of a run configuration's TOML text, the defaults where it is
    /// silent, validated. Errors as the core's for its tables: a TOML error (an unknown key,
    /// a value of the wrong type) at its line and column, a range error by its field.
    ///
    /// ```
    /// use gatebot_reality::RealityParams;
    /// let p = RealityParams::from_toml("[reality]\nmass = 0.1\n").unwrap();
    /// assert_eq!(p.mass, 0.1);
    /// let err = RealityParams::from_toml("[reality]\nwheel_gain_sd = -1.0\n").unwrap_err();
    /// assert_eq!(err.to_string(), "reality.wheel_gain_sd: must be a finite number ≥ 0");
    /// ```
    pub fn from_toml(text: &str) -> Result<Self, ConfigError> {
        let file: ConfigText = toml::from_str(text).map_err(|e| config_toml_error(text, &e))?;
        file.reality.validate()?;
        Ok(file.reality)
    }

    /// Checks every field's range; the error names `reality.FIELD`.
    pub fn validate(&self) -> Result<(), FieldError> {
        let bad =
            |field: &str, reason: &str| Err(FieldError::new(format!("reality.{field}"), reason));
        let within = |v: f64, lo: f64, hi: f64| v.is_finite() && (lo..=hi).contains(&v);
        if !within(self.physics_hz, 10.0, 10_000.0) {
            return bad("physics_hz", "must be a number in 10..=10000");
        }
        if !(within(self.control_period, 0.0, 10.0) && self.control_period > 0.0) {
            return bad("control_period", "must be a number in (0, 10]");
        }
        if self.motor_delay_steps >= self.steps_per_motion() {
            return bad(
                "motor_delay_steps",
                "must be fewer than the physics steps in one control period",
            );
        }
        if !(within(self.mass, 0.0, 100.0) && self.mass > 0.0) {
            return bad("mass", "must be a number in (0, 100]");
        }
        if !within(self.ir_cone_deg, 0.0, 90.0) {
            return bad("ir_cone_deg", "must be a number in 0..=90");
        }
        if !(1..=64).contains(&self.ir_rays) {
            return bad("ir_rays", "must be in 1..=64");
        }
        if !within(self.ir_miss, 0.0, 1.0) {
            return bad("ir_miss", "must be a probability, in 0..=1");
        }
        if !within(self.wheel_slip, 0.0, 1.0) {
            return bad("wheel_slip", "must be a share, in 0..=1");
        }
        let deviations = [
            ("motor_time_constant", self.motor_time_constant),
            ("wheel_gain_sd", self.wheel_gain_sd),
            ("command_sd", self.command_sd),
            ("ir_threshold_sd", self.ir_threshold_sd),
            ("ir_reading_sd", self.ir_reading_sd),
            ("camera_sd_deg", self.camera_sd_deg),
            ("obstacle_shift_sd", self.obstacle_shift_sd),
            ("obstacle_turn_sd_deg", self.obstacle_turn_sd_deg),
            ("encoder_scale_sd", self.encoder_scale_sd),
            ("encoder_noise_sd", self.encoder_noise_sd),
        ];
        for (field, value) in deviations {
            if !within(value, 0.0, f64::MAX) {
                return bad(field, "must be a finite number ≥ 0");
            }
        }
        Ok(())
    }
}
