//! Units as FMI's `UnitDefinitions` and SSP's `ssd:Units` define them: a name, the exponents of
//! the SI base units (kg, m, s, A, K, mol, cd, and rad, which FMI and SSP count as a base unit),
//! and `value_SI = factor · value + offset`. A connection between two defined units of the same
//! exponents converts; between different exponents it is an error.

/// The base units' attribute names, in the order of [`Unit::exponents`].
pub const BASE: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    pub name: String,
    pub exponents: [i32; 8],
    pub factor: f64,
    pub offset: f64,
}

impl Unit {
    /// A unit from a `BaseUnit` element's attributes (absent ones: exponent 0, factor 1,
    /// offset 0); `attribute` reads one, or says why it is not a number.
    pub fn from_attributes(name: &str, attribute: impl Fn(&str) -> Option<String>) -> Result<Unit, String> {
        let mut exponents = [0; 8];
        for (e, base) in exponents.iter_mut().zip(BASE) {
            if let Some(v) = attribute(base) {
                *e = v.trim().parse().map_err(|_| format!("unit \"{name}\": {base}=\"{v}\" is not a whole number"))?;
            }
        }
        let real = |key: &str, default: f64| match attribute(key) {
            Some(v) => v
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("unit \"{name}\": {key}=\"{v}\" is not a finite number")),
            None => Ok(default),
        };
        let factor = real("factor", 1.0)?;
        if factor == 0.0 {
            return Err(format!("unit \"{name}\": factor 0 makes every value the same"));
        }
        Ok(Unit { name: name.to_string(), exponents, factor, offset: real("offset", 0.0)? })
    }

    /// The definition as messages show it: "1000 m", "1.8 K + 255.37", "kg.m2/s2".
    pub fn definition(&self) -> String {
        let scale = if self.factor == 1.0 { String::new() } else { format!("{} ", self.factor) };
        let shift = if self.offset == 0.0 { String::new() } else { format!(" + {}", self.offset) };
        format!("{scale}{}{shift}", self.dimension())
    }

    /// The same conversion to SI (exponents, factor and offset): two definitions that agree.
    pub fn same_as(&self, other: &Unit) -> bool {
        self.exponents == other.exponents && self.factor == other.factor && self.offset == other.offset
    }

    /// The exponents as a product of base units, for messages ("kg.m2/s2", "1").
    pub fn dimension(&self) -> String {
        let part = |sign: i32| {
            let factors: Vec<String> = BASE
                .iter()
                .zip(self.exponents)
                .filter(|(_, e)| e.signum() == sign)
                .map(|(b, e)| if e.abs() == 1 { b.to_string() } else { format!("{b}{}", e.abs()) })
                .collect();
            factors.join(".")
        };
        match (part(1), part(-1)) {
            (up, down) if up.is_empty() && down.is_empty() => "1".into(),
            (up, down) if down.is_empty() => up,
            (up, down) => format!("{}/{down}", if up.is_empty() { "1" } else { &up }),
        }
    }
}

/// `to = factor · from + offset` for a value in unit `from` given in unit `to`, or why there is
/// none (different base-unit exponents).
pub fn conversion(from: &Unit, to: &Unit) -> Result<(f64, f64), String> {
    if from.exponents != to.exponents {
        return Err(format!("{} ({}) and {} ({}) are not of the same quantity", from.name, from.dimension(), to.name, to.dimension()));
    }
    Ok((from.factor / to.factor, (from.offset - to.offset) / to.factor))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(name: &str, attributes: &[(&str, &str)]) -> Unit {
        Unit::from_attributes(name, |k| attributes.iter().find(|(a, _)| *a == k).map(|(_, v)| v.to_string())).unwrap()
    }

    #[test]
    fn conversions_between_units_of_one_quantity() {
        let (m, mm) = (unit("m", &[("m", "1")]), unit("mm", &[("m", "1"), ("factor", "0.001")]));
        assert_eq!(conversion(&m, &mm).unwrap(), (1000.0, 0.0));
        let (deg, rad) = (unit("deg", &[("rad", "1"), ("factor", "0.017453292519943295")]), unit("rad", &[("rad", "1")]));
        assert_eq!(conversion(&deg, &rad).unwrap(), (std::f64::consts::PI / 180.0, 0.0));
        // degC -> K: 20 degC is 293.15 K; K -> degC back.
        let (c, k) = (unit("degC", &[("K", "1"), ("offset", "273.15")]), unit("K", &[("K", "1")]));
        let (f, o) = conversion(&c, &k).unwrap();
        assert_eq!(f * 20.0 + o, 293.15);
        let (f, o) = conversion(&k, &c).unwrap();
        assert!((f * 293.15 + o - 20.0).abs() < 1e-12);
    }

    #[test]
    fn different_quantities_do_not_convert_and_say_why() {
        let (m, s) = (unit("m", &[("m", "1")]), unit("s", &[("s", "1")]));
        assert_eq!(conversion(&m, &s).unwrap_err(), "m (m) and s (s) are not of the same quantity");
        let torque = unit("N.m", &[("kg", "1"), ("m", "2"), ("s", "-2")]);
        assert_eq!(torque.dimension(), "kg.m2/s2");
        assert_eq!(unit("1/s", &[("s", "-1")]).dimension(), "1/s");
        assert_eq!(unit("one", &[]).dimension(), "1");
        let bad = Unit::from_attributes("x", |k| (k == "m").then(|| "1.5".to_string())).unwrap_err();
        assert_eq!(bad, "unit \"x\": m=\"1.5\" is not a whole number");
    }
}
