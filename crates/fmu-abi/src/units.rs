//! Every unit a model may declare, with its SI base-unit exponents for UnitDefinitions.
//! A unit missing here is an error when the model description is generated.

/// Exponents of kg, m, s, A, K, mol, cd, rad (FMI `BaseUnit` attributes), factor 1, offset 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct BaseUnit {
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub k: i32,
    pub mol: i32,
    pub cd: i32,
    pub rad: i32,
}

const fn unit(kg: i32, m: i32, s: i32, rad: i32) -> BaseUnit {
    BaseUnit { kg, m, s, a: 0, k: 0, mol: 0, cd: 0, rad }
}

/// (name, exponents). Names follow the FMI/Modelica convention ("N.m", "m/s2").
pub const UNITS: &[(&str, BaseUnit)] = &[
    ("s", unit(0, 0, 1, 0)),
    ("1/s", unit(0, 0, -1, 0)),
    ("1/s2", unit(0, 0, -2, 0)),
    ("m", unit(0, 1, 0, 0)),
    ("m/s", unit(0, 1, -1, 0)),
    ("m/s2", unit(0, 1, -2, 0)),
    ("rad", unit(0, 0, 0, 1)),
    ("rad/s", unit(0, 0, -1, 1)),
    ("rad/s2", unit(0, 0, -2, 1)),
    ("kg", unit(1, 0, 0, 0)),
    ("kg/s", unit(1, 0, -1, 0)),
    ("N", unit(1, 1, -2, 0)),
    ("N/m", unit(1, 0, -2, 0)),
    ("N/m3", unit(1, -2, -2, 0)),
    ("N.m", unit(1, 2, -2, 0)),
    ("kg.m2", unit(1, 2, 0, 0)),
    // Hub acceleration per unit torque (EQ 21's B): rad/s2 per N.m.
    ("rad/(N.m.s2)", BaseUnit { kg: -1, m: -2, s: 0, a: 0, k: 0, mol: 0, cd: 0, rad: 1 }),
    ("Pa", unit(1, -1, -2, 0)),
    ("m3/s", unit(0, 3, -1, 0)),
    ("m3", unit(0, 3, 0, 0)),
    ("kg/m3", unit(1, -3, 0, 0)),
];

pub fn base_unit(name: &str) -> Option<BaseUnit> {
    UNITS.iter().find(|(n, _)| *n == name).map(|(_, u)| *u)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn newton_metre_is_kg_m2_per_s2() {
        assert_eq!(base_unit("N.m"), Some(unit(1, 2, -2, 0)));
        assert_eq!(base_unit("furlong"), None);
    }

    #[test]
    fn names_are_unique() {
        for (i, (a, _)) in UNITS.iter().enumerate() {
            assert!(UNITS[i + 1..].iter().all(|(b, _)| a != b), "{a} twice");
        }
    }
}
