//! The bank's sensors: an encoder and a tachometer per joint, in measurement order encoder 1,
//! tachometer 1, encoder 2, ... (S = 2N). Which kind a sensor is and which joint and state it
//! reads is said here once; the rest of the crate asks.

use serde::{Deserialize, Serialize};

/// What a sensor measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SensorKind {
    /// A joint's angle [rad].
    Encoder = 0,
    /// A joint's rate [rad/s].
    Tachometer = 1,
}

impl SensorKind {
    pub const fn unit(self) -> &'static str {
        match self {
            SensorKind::Encoder => "rad",
            SensorKind::Tachometer => "rad/s",
        }
    }

    /// As the variables' names spell it.
    pub const fn name(self) -> &'static str {
        match self {
            SensorKind::Encoder => "encoder",
            SensorKind::Tachometer => "tach",
        }
    }
}

/// A sensor, by its place in measurement order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Sensor(pub usize);

impl Sensor {
    pub const fn kind(self) -> SensorKind {
        if self.0.is_multiple_of(2) {
            SensorKind::Encoder
        } else {
            SensorKind::Tachometer
        }
    }

    /// The joint it reads (from 0).
    pub const fn joint(self) -> usize {
        self.0 / 2
    }

    /// The index of the state [θ, θ̇] (S = 2N entries) it measures: an encoder its joint's
    /// angle, a tachometer its joint's rate.
    pub const fn state<const S: usize>(self) -> usize {
        match self.kind() {
            SensorKind::Encoder => self.joint(),
            SensorKind::Tachometer => S / 2 + self.joint(),
        }
    }

    /// Its kind's entry of a value given per kind (`[encoder, tachometer]`).
    pub fn pick<T: Copy>(self, per_kind: [T; 2]) -> T {
        per_kind[self.kind() as usize]
    }

    /// `encoder_1`, `tach_1`, `encoder_2`, ...
    pub fn name(self) -> String {
        format!("{}_{}", self.kind().name(), self.joint() + 1)
    }

    /// Its item in the `isolated` output: its place from 1 (0 is "none").
    pub const fn item(isolation: Option<Sensor>) -> i64 {
        match isolation {
            Some(Sensor(s)) => s as i64 + 1,
            None => 0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sensors_alternate_encoder_and_tachometer_joint_by_joint() {
        let names: Vec<String> = (0..6).map(|s| Sensor(s).name()).collect();
        assert_eq!(names, ["encoder_1", "tach_1", "encoder_2", "tach_2", "encoder_3", "tach_3"]);
        assert_eq!((0..6).map(|s| Sensor(s).state::<6>()).collect::<Vec<_>>(), [0, 3, 1, 4, 2, 5]);
        assert_eq!(Sensor(3).pick([2e-3, 5e-2]), 5e-2);
        assert_eq!((Sensor::item(None), Sensor::item(Some(Sensor(3)))), (0, 4));
    }
}
