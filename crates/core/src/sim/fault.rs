//! Failures of the robot's hardware (paper §7.2's outlook: off-line evolution "cannot take into
//! account failures of the robot hardware itself"): IR sensors that go blind or stick at 1,
//! and a wheel that weakens, each from a leg or a motion on. [`Fault`] is the spec the command
//! line reads (`blind:F,FL@leg=16`, `stuck1:R@step=2000`, `motor:left=0.7@leg=20`);
//! [`Faulty`] is any model of the world with a fault's sensors applied. A weak wheel is the
//! physical model's to apply (it knows its motors); [`Fault::wheel_gains`] says how weak.

use crate::error::FieldError;
use crate::sim::robot::{Motion, Pose};
use crate::sim::simulator::Simulator;

/// The names of the 6 proximity inputs x0..x5, as a fault spec names them.
pub const SENSOR_NAMES: [&str; 6] = ["L", "FL", "F", "FR", "R", "B"];

/// What fails.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FaultKind {
    /// The sensors of the mask (bit i = input xi) read 0 whatever is near.
    Blind(u8),
    /// The sensors of the mask read 1 whatever is near.
    Stuck1(u8),
    /// Each wheel's speed is multiplied by its gain, left and right.
    Motor([f64; 2]),
}

/// When a fault starts: at the start of a leg (counted from 0), or at a real motion (counted
/// from 0, over the whole run).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Onset {
    /// From leg number N on.
    Leg(u64),
    /// From motion number N on.
    Step(u64),
}

/// A failure of the robot and when it starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fault {
    /// What fails.
    pub kind: FaultKind,
    /// From when.
    pub onset: Onset,
}

impl Fault {
    /// Reads a spec: `KIND:WHAT@leg=N` or `KIND:WHAT@step=N`, where KIND is `blind` or
    /// `stuck1` with WHAT a comma-separated list of sensors ([`SENSOR_NAMES`]), or `motor` with
    /// WHAT `left=G`, `right=G` or both (`left=0.7,right=0.9`), each gain in [0, 1].
    ///
    /// # Errors
    ///
    /// A [`FieldError`] naming the part of the spec that is wrong: `fault.kind`,
    /// `fault.sensors`, `fault.wheels` or `fault.onset`.
    pub fn parse(spec: &str) -> Result<Self, FieldError> {
        let (what, onset) = spec.split_once('@').ok_or_else(|| {
            FieldError::new(
                "fault.onset",
                format!("`{spec}` has no `@leg=N` or `@step=N`"),
            )
        })?;
        let (kind, parts) = what
            .split_once(':')
            .ok_or_else(|| FieldError::new("fault.kind", format!("`{what}` is not KIND:WHAT")))?;
        let kind = match kind {
            "blind" => FaultKind::Blind(sensor_mask(parts)?),
            "stuck1" => FaultKind::Stuck1(sensor_mask(parts)?),
            "motor" => FaultKind::Motor(wheel_gains(parts)?),
            other => {
                return Err(FieldError::new(
                    "fault.kind",
                    format!("unknown kind `{other}` (blind, stuck1 or motor)"),
                ));
            }
        };
        Ok(Self {
            kind,
            onset: parse_onset(onset)?,
        })
    }

    /// Whether the fault has started at motion `motion` of leg `leg`.
    pub fn active(&self, leg: u64, motion: u64) -> bool {
        match self.onset {
            Onset::Leg(n) => leg >= n,
            Onset::Step(n) => motion >= n,
        }
    }

    /// The sensed input state `inputs` as the failed sensors give it.
    pub fn sensed(&self, inputs: u8) -> u8 {
        match self.kind {
            FaultKind::Blind(mask) => inputs & !mask,
            FaultKind::Stuck1(mask) => inputs | mask,
            FaultKind::Motor(_) => inputs,
        }
    }

    /// The wheels' gains, left and right (1 and 1 unless a motor fails).
    pub fn wheel_gains(&self) -> [f64; 2] {
        match self.kind {
            FaultKind::Motor(gains) => gains,
            _ => [1.0; 2],
        }
    }

    /// The sensors that fail (bit i = input xi; none for a motor).
    pub fn sensors(&self) -> u8 {
        match self.kind {
            FaultKind::Blind(mask) | FaultKind::Stuck1(mask) => mask,
            FaultKind::Motor(_) => 0,
        }
    }

    /// The spec again, as [`Fault::parse`] reads it.
    pub fn spec(&self) -> String {
        let what = match self.kind {
            FaultKind::Blind(mask) => format!("blind:{}", sensor_list(mask)),
            FaultKind::Stuck1(mask) => format!("stuck1:{}", sensor_list(mask)),
            FaultKind::Motor([l, r]) => format!("motor:left={l},right={r}"),
        };
        match self.onset {
            Onset::Leg(n) => format!("{what}@leg={n}"),
            Onset::Step(n) => format!("{what}@step={n}"),
        }
    }
}

/// The mask of a comma-separated list of sensor names.
fn sensor_mask(list: &str) -> Result<u8, FieldError> {
    let mut mask = 0u8;
    for name in list.split(',') {
        let i = SENSOR_NAMES
            .iter()
            .position(|s| *s == name)
            .ok_or_else(|| {
                FieldError::new(
                    "fault.sensors",
                    format!(
                        "no sensor `{name}` (the sensors are {})",
                        SENSOR_NAMES.join(", ")
                    ),
                )
            })?;
        mask |= 1 << i;
    }
    Ok(mask)
}

/// The names of the sensors of `mask`, comma-separated.
pub fn sensor_list(mask: u8) -> String {
    let names: Vec<&str> = (0..6)
        .filter(|i| mask & (1 << i) != 0)
        .map(|i| SENSOR_NAMES[i])
        .collect();
    names.join(",")
}

/// The gains of `left=G,right=G` (either or both).
fn wheel_gains(list: &str) -> Result<[f64; 2], FieldError> {
    let mut gains = [1.0; 2];
    for part in list.split(',') {
        let bad = || {
            FieldError::new(
                "fault.wheels",
                format!("`{part}` is not left=G or right=G with G in [0, 1]"),
            )
        };
        let (wheel, gain) = part.split_once('=').ok_or_else(bad)?;
        let w = match wheel {
            "left" => 0,
            "right" => 1,
            _ => return Err(bad()),
        };
        let g: f64 = gain.parse().map_err(|_| bad())?;
        if !(0.0..=1.0).contains(&g) {
            return Err(bad());
        }
        gains[w] = g;
    }
    Ok(gains)
}

fn parse_onset(onset: &str) -> Result<Onset, FieldError> {
    let bad = || {
        FieldError::new(
            "fault.onset",
            format!("`@{onset}` is not `@leg=N` or `@step=N` with N a whole number"),
        )
    };
    let (unit, n) = onset.split_once('=').ok_or_else(bad)?;
    let n: u64 = n.parse().map_err(|_| bad())?;
    match unit {
        "leg" => Ok(Onset::Leg(n)),
        "step" => Ok(Onset::Step(n)),
        _ => Err(bad()),
    }
}

/// A model of the world whose robot senses through failed sensors from motion `from` of the
/// leg on (0: from the leg's start; `u64::MAX`: never). The robot carries its motions of the
/// leg.
#[derive(Debug, Clone)]
pub struct Faulty<S> {
    inner: S,
    fault: Option<Fault>,
    from: u64,
}

impl<S: Simulator> Faulty<S> {
    /// `inner` with `fault`'s sensors failing from motion `from` of each leg on.
    pub fn new(inner: S, fault: Option<Fault>, from: u64) -> Self {
        Self { inner, fault, from }
    }

    /// The model without its fault.
    pub fn inner(&self) -> &S {
        &self.inner
    }
}

impl<S: Simulator> Simulator for Faulty<S> {
    type Robot = (S::Robot, u64);

    fn place(&self, pose: Pose) -> Self::Robot {
        (self.inner.place(pose), 0)
    }

    fn pose(&self, robot: &Self::Robot) -> Pose {
        self.inner.pose(&robot.0)
    }

    fn step(
        &self,
        robot: &mut Self::Robot,
        decide: impl FnOnce(u8) -> Motion,
    ) -> (u8, Motion, bool) {
        let failed = self.fault.filter(|_| robot.1 >= self.from);
        robot.1 += 1;
        let mut sensed = 0;
        let (_, motion, hit) = self.inner.step(&mut robot.0, |inputs| {
            sensed = failed.map_or(inputs, |f| f.sensed(inputs));
            decide(sensed)
        });
        (sensed, motion, hit)
    }

    fn encoders(&self, robot: &Self::Robot) -> Option<(f64, f64)> {
        self.inner.encoders(&robot.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::task::{Controller, Task};

    #[test]
    fn specs_are_read_and_written_back() {
        for spec in [
            "blind:FL,F@leg=16",
            "stuck1:R@step=2000",
            "motor:left=0.7,right=1@leg=20",
        ] {
            assert_eq!(Fault::parse(spec).unwrap().spec(), spec);
        }
        let blind = Fault::parse("blind:FL,F@leg=16").unwrap();
        assert_eq!(blind.kind, FaultKind::Blind(0b0110));
        assert_eq!(blind.sensed(0xff), 0xf9);
        assert!(!blind.active(15, 1_000_000) && blind.active(16, 0));
        let stuck = Fault::parse("stuck1:R@step=2000").unwrap();
        assert_eq!(stuck.sensed(0), 1 << 4);
        assert!(!stuck.active(99, 1999) && stuck.active(0, 2000));
        let motor = Fault::parse("motor:left=0.7@leg=20").unwrap();
        assert_eq!(motor.wheel_gains(), [0.7, 1.0]);
        assert_eq!(motor.sensed(0x3f), 0x3f);
    }

    #[test]
    fn bad_specs_name_their_part() {
        for (spec, field) in [
            ("blind:F,FL", "fault.onset"),
            ("melt:F@leg=1", "fault.kind"),
            ("blind@leg=1", "fault.kind"),
            ("blind:F,XX@leg=1", "fault.sensors"),
            ("stuck1:@leg=1", "fault.sensors"),
            ("motor:left=1.5@leg=1", "fault.wheels"),
            ("motor:middle=0.5@leg=1", "fault.wheels"),
            ("blind:F@leg=-1", "fault.onset"),
            ("blind:F@time=3", "fault.onset"),
        ] {
            assert_eq!(Fault::parse(spec).unwrap_err().field, field, "{spec}");
        }
    }

    /// A blind front in the exact simulator: the controller sees the front sensor's bit as 0
    /// from the motion the fault starts at, and the leg is the exact one before it.
    #[test]
    fn a_faulty_model_senses_through_the_failed_sensors() {
        let task = Task::builtin("concave");
        let controller = Controller::from_pla(&crate::ehw::handcoded::pla()).unwrap();
        let fault = Fault::parse("blind:L,FL,F,FR,R,B@leg=0").unwrap();
        let healthy = Faulty::new(task.scene().clone(), Some(fault), u64::MAX);
        let blind = Faulty::new(task.scene().clone(), Some(fault), 0);
        let start = task.world().start;
        let (mut a, mut b, mut c) = (healthy.place(start), blind.place(start), {
            task.scene().place(start)
        });
        let mut proximity_seen = false;
        for _ in 0..100 {
            let (ia, _, ha) = healthy.step(&mut a, |x| controller.motion(x));
            let (ic, _, _) = Simulator::step(task.scene(), &mut c, |x| controller.motion(x));
            let (ib, _, hb) = blind.step(&mut b, |x| controller.motion(x));
            assert_eq!(ia, ic);
            assert_eq!(ib & 0x3f, 0);
            proximity_seen |= ia & 0x3f != 0;
            if ha || hb {
                break;
            }
        }
        assert!(proximity_seen);
    }
}
