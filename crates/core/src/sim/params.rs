//! The robot model as plain data (SPEC §2, paper §2): the robot's size, its sensors' range, the
//! length of a motion step, the reach radius and the step limit of a leg. It has the SPEC's
//! defaults and is checked once by [`ModelParams::validate`].

use serde::{Deserialize, Serialize};

use crate::error::FieldError;

/// The simulated robot and task. Lengths in metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelParams {
    /// Robot diameter; also the wheel base (paper: 25 cm).
    pub robot_diameter: f64,
    /// Length of each IR ray beyond the periphery (paper: 30 cm).
    pub sensor_range: f64,
    /// Wheel travel `d` of one motion step (SPEC default 5 cm).
    pub step_length: f64,
    /// A reach: robot centre within this distance of the target (SPEC default 30 cm).
    pub reach_radius: f64,
    /// A leg longer than this many steps is `stuck` (SPEC default 400).
    pub max_steps: u32,
    /// Extra clearance of generated restart positions beyond a robot radius (SPEC: 5 cm).
    pub restart_clearance: f64,
}

impl Default for ModelParams {
    fn default() -> Self {
        Self {
            robot_diameter: 0.25,
            sensor_range: 0.30,
            step_length: 0.05,
            reach_radius: 0.30,
            max_steps: 400,
            restart_clearance: 0.2,
        }
    }
}

impl ModelParams {
    /// Half the robot diameter.
    pub fn robot_radius(&self) -> f64 {
        self.robot_diameter / 2.0
    }

    /// Checks every field's range.
    pub fn validate(&self) -> Result<(), FieldError> {
        positive("model.robot_diameter", self.robot_diameter, 10.0)?;
        positive("model.sensor_range", self.sensor_range, 10.0)?;
        positive("model.step_length", self.step_length, self.robot_diameter)?;
        positive("model.reach_radius", self.reach_radius, 100.0)?;
        if !(1..=1_000_000).contains(&self.max_steps) {
            return Err(FieldError::new("model.max_steps", "must be in 1..=1000000"));
        }
        if !(self.restart_clearance.is_finite() && (0.0..=10.0).contains(&self.restart_clearance)) {
            return Err(FieldError::new(
                "model.restart_clearance",
                "must be in 0..=10 metres",
            ));
        }
        Ok(())
    }
}

pub(crate) fn positive(field: &str, v: f64, max: f64) -> Result<(), FieldError> {
    if v.is_finite() && v > 0.0 && v <= max {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("must be a number in (0, {max}], found {v}"),
        ))
    }
}

pub(crate) fn probability(field: &str, p: f64) -> Result<(), FieldError> {
    if p.is_finite() && (0.0..=1.0).contains(&p) {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("must be a probability in [0, 1], found {p}"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        ModelParams::default().validate().unwrap();
    }

    #[test]
    fn bad_values_name_their_field() {
        let m = ModelParams {
            step_length: f64::NAN,
            ..Default::default()
        };
        assert_eq!(m.validate().unwrap_err().field, "model.step_length");
    }
}
