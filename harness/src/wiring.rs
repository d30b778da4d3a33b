//! A system resolved for stepping: every published output gets a slot in one `values` array;
//! every input knows the slot it reads (with its linear transformation) and the modifier a
//! scenario put on it. Per component and FMI type, the inputs are set and the outputs got in one
//! call each, through buffers allocated here, before the first step.

use crate::loading::{Causality, Instance, VarInfo, VarType};
use crate::system::{ParameterValue, System};
use crate::Error;

/// What a scenario event does to a value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Modifier {
    None,
    Override(f64),
    Bias(f64),
}

impl Modifier {
    #[inline]
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Modifier::None => x,
            Modifier::Override(v) => v,
            Modifier::Bias(b) => x + b,
        }
    }
}

/// Where a connected input reads from: `factor · values[slot] + offset`.
#[derive(Clone, Copy)]
pub struct Source {
    pub slot: usize,
    pub factor: f64,
    pub offset: f64,
}

/// The FMI types the master exchanges, in port order.
pub const TYPES: [VarType; 4] = [VarType::Real, VarType::Integer, VarType::Boolean, VarType::Enumeration];

// The hot path (set_inputs, get_outputs) treats port type 0 as Real.
const _: () = assert!(matches!(TYPES[0], VarType::Real));

pub fn type_index(t: VarType) -> Option<usize> {
    TYPES.iter().position(|x| *x == t)
}

/// The inputs and outputs of one type of one component.
#[derive(Default)]
pub struct Ports {
    pub in_vrs: Vec<u32>,
    /// Where each input comes from (`None`: unconnected, kept at `base`).
    pub sources: Vec<Option<Source>>,
    pub base: Vec<f64>,
    pub in_mods: Vec<Modifier>,
    pub in_buf: Vec<f64>,
    pub out_vrs: Vec<u32>,
    pub out_slots: Vec<usize>,
    pub out_mods: Vec<Modifier>,
    pub out_buf: Vec<f64>,
    int_scratch: Vec<i32>,
    wide_scratch: Vec<i64>,
    bool_scratch: Vec<bool>,
}

impl Ports {
    /// The value input `i` is given: its source (or base) with its modifier.
    #[inline]
    pub fn input_value(&self, i: usize, values: &[f64]) -> f64 {
        let raw = match self.sources[i] {
            Some(s) => values[s.slot] * s.factor + s.offset,
            None => self.base[i],
        };
        self.in_mods[i].apply(raw)
    }

    /// The index of input `vr`, added unconnected if it is not there yet.
    pub fn input(&mut self, vr: u32) -> usize {
        match self.in_vrs.iter().position(|x| *x == vr) {
            Some(i) => i,
            None => self.add_input(vr, None),
        }
    }

    fn add_input(&mut self, vr: u32, source: Option<Source>) -> usize {
        self.in_vrs.push(vr);
        self.sources.push(source);
        self.base.push(0.0);
        self.in_mods.push(Modifier::None);
        self.in_buf.push(f64::NAN);
        self.in_vrs.len() - 1
    }
}

/// One component: its instance, rate and ports by type.
pub struct Node {
    pub instance: Instance,
    pub rate: u64,
    pub ports: [Ports; 4],
    /// 1 + the highest port type in use (1: Real only).
    types_used: usize,
}

impl Node {
    pub fn new(instance: Instance, rate: u64) -> Node {
        Node { instance, rate, ports: Default::default(), types_used: TYPES.len() }
    }

    /// Whether the node starts a step at tick k (no division for the common rate 1).
    #[inline]
    pub fn starts(&self, k: u64) -> bool {
        self.rate == 1 || k.is_multiple_of(self.rate)
    }

    /// Whether a step of the node ends at tick k + 1.
    #[inline]
    pub fn ends(&self, k: u64) -> bool {
        self.rate == 1 || (k + 1).is_multiple_of(self.rate)
    }

    /// Set the inputs of a discrete type (Integer, Boolean, Enumeration) from their buffer:
    /// out of the hot path, which is Real.
    #[cold]
    #[inline(never)]
    fn set_discrete(instance: &mut Instance, ty: usize, p: &mut Ports) -> Result<(), Error> {
        match TYPES[ty] {
            VarType::Integer => {
                p.int_scratch.clear();
                for v in &p.in_buf {
                    p.int_scratch
                        .push(int32(*v).map_err(|m| Error::Settings(format!("instance \"{}\": an Integer input: {m}", instance.name)))?);
                }
                instance.set_integer(&p.in_vrs, &p.int_scratch)
            }
            VarType::Enumeration => {
                p.wide_scratch.clear();
                for v in &p.in_buf {
                    p.wide_scratch.push(
                        int64(*v).map_err(|m| Error::Settings(format!("instance \"{}\": an Enumeration input: {m}", instance.name)))?,
                    );
                }
                instance.set_enumeration(&p.in_vrs, &p.wide_scratch)
            }
            _ => {
                p.bool_scratch.clear();
                p.bool_scratch.extend(p.in_buf.iter().map(|v| *v != 0.0));
                instance.set_boolean(&p.in_vrs, &p.bool_scratch)
            }
        }
    }

    /// Read the outputs of a discrete type into their buffer (as numbers).
    #[cold]
    #[inline(never)]
    fn get_discrete(instance: &mut Instance, ty: usize, p: &mut Ports) -> Result<(), Error> {
        match TYPES[ty] {
            VarType::Integer => {
                p.int_scratch.resize(p.out_vrs.len(), 0);
                instance.get_integer(&p.out_vrs, &mut p.int_scratch)?;
                p.out_buf.iter_mut().zip(&p.int_scratch).for_each(|(o, i)| *o = *i as f64);
            }
            VarType::Enumeration => {
                p.wide_scratch.resize(p.out_vrs.len(), 0);
                instance.get_enumeration(&p.out_vrs, &mut p.wide_scratch)?;
                p.out_buf.iter_mut().zip(&p.wide_scratch).for_each(|(o, i)| *o = *i as f64);
            }
            _ => {
                p.bool_scratch.resize(p.out_vrs.len(), false);
                instance.get_boolean(&p.out_vrs, &mut p.bool_scratch)?;
                p.out_buf.iter_mut().zip(&p.bool_scratch).for_each(|(o, b)| *o = *b as u8 as f64);
            }
        }
        Ok(())
    }

    /// Set every input from the published values. With `TRACK`, returns whether any input
    /// changed (initialization); stepping does not need to know.
    #[inline]
    pub fn set_inputs<const TRACK: bool>(&mut self, values: &[f64]) -> Result<bool, Error> {
        let mut changed = false;
        for ty in 0..self.types_used {
            let p = &mut self.ports[ty];
            if p.in_vrs.is_empty() {
                continue;
            }
            for (i, (source, modifier)) in p.sources.iter().zip(&p.in_mods).enumerate() {
                let raw = match source {
                    Some(s) => values[s.slot] * s.factor + s.offset,
                    None => p.base[i],
                };
                let v = modifier.apply(raw);
                if TRACK {
                    changed |= v.to_bits() != p.in_buf[i].to_bits();
                }
                p.in_buf[i] = v;
            }
            if ty == 0 {
                self.instance.set_real(&p.in_vrs, &p.in_buf)?;
            } else {
                Self::set_discrete(&mut self.instance, ty, p)?;
            }
        }
        Ok(changed)
    }

    /// Read every published output into `values`.
    #[inline]
    pub fn get_outputs(&mut self, values: &mut [f64]) -> Result<(), Error> {
        for ty in 0..self.types_used {
            let p = &mut self.ports[ty];
            if p.out_vrs.is_empty() {
                continue;
            }
            if ty == 0 {
                self.instance.get_real(&p.out_vrs, &mut p.out_buf)?;
            } else {
                Self::get_discrete(&mut self.instance, ty, p)?;
            }
            for ((slot, modifier), raw) in p.out_slots.iter().zip(&p.out_mods).zip(&p.out_buf) {
                values[*slot] = modifier.apply(*raw);
            }
        }
        Ok(())
    }

    /// Only the port types in use are looked at while stepping.
    fn finish(&mut self) {
        self.types_used =
            (0..TYPES.len()).rev().find(|&t| !self.ports[t].in_vrs.is_empty() || !self.ports[t].out_vrs.is_empty()).map_or(1, |t| t + 1);
    }
}

/// The system's components and the published values they exchange.
pub struct Network {
    pub nodes: Vec<Node>,
    pub names: Vec<String>,
    by_name: std::collections::HashMap<String, usize>,
    /// One value per published output.
    pub values: Vec<f64>,
}

impl Network {
    /// Resolve the system's connections against the instances (one per component, in order).
    pub fn new(system: &System, nodes: Vec<Node>) -> Result<Network, Error> {
        let names: Vec<String> = system.components.iter().map(|c| c.name.clone()).collect();
        let by_name = names.iter().enumerate().map(|(i, n)| (n.clone(), i)).collect();
        let mut network = Network { nodes, names, by_name, values: Vec::new() };
        let sys_err = |line: usize, message: String| Error::System { file: system.file.display().to_string(), line: Some(line), message };
        for c in &system.connections {
            let (a, b) = (network.index(&c.from.0).unwrap_or(0), network.index(&c.to.0).unwrap_or(0));
            let va = network.variable(a, &c.from.1).ok_or_else(|| {
                sys_err(c.line, format!("connection from {}.{}: {} has no variable \"{}\"", c.from.0, c.from.1, c.from.0, c.from.1))
            })?;
            let vb = network.variable(b, &c.to.1).ok_or_else(|| {
                sys_err(c.line, format!("connection to {}.{}: {} has no variable \"{}\"", c.to.0, c.to.1, c.to.0, c.to.1))
            })?;
            if va.causality != Causality::Output {
                return Err(sys_err(
                    c.line,
                    format!("{}.{} is {} {}, not an output", c.from.0, c.from.1, article(va.causality.as_str()), va.causality),
                ));
            }
            if vb.causality != Causality::Input {
                return Err(sys_err(
                    c.line,
                    format!("{}.{} is {} {}, not an input", c.to.0, c.to.1, article(vb.causality.as_str()), vb.causality),
                ));
            }
            if va.ty != vb.ty || va.ty == VarType::Other || va.is_array || vb.is_array {
                return Err(sys_err(
                    c.line,
                    format!("type mismatch: {}.{} is {}, {}.{} is {}", c.from.0, c.from.1, va.type_name, c.to.0, c.to.1, vb.type_name),
                ));
            }
            let ty = type_index(va.ty).unwrap_or(0);
            let slot = network.output_slot(a, ty, va.vr);
            network.nodes[b].ports[ty].add_input(vb.vr, Some(Source { slot, factor: c.factor, offset: c.offset }));
        }
        Ok(network)
    }

    pub fn index(&self, name: &str) -> Option<usize> {
        self.by_name.get(name).copied()
    }

    /// The description of variable `name` of node `node`.
    pub fn variable(&self, node: usize, name: &str) -> Option<VarInfo> {
        self.nodes[node].instance.fmu.info.variable(name).cloned()
    }

    /// The node of an instance, or an error listing the instances.
    pub fn node(&self, name: &str) -> Result<usize, Error> {
        self.index(name).ok_or_else(|| Error::Settings(format!("no instance \"{name}\" (instances: {})", self.names.join(", "))))
    }

    /// The slot output `vr` of type `ty` of `node` publishes into, created on first use.
    pub fn output_slot(&mut self, node: usize, ty: usize, vr: u32) -> usize {
        let p = &mut self.nodes[node].ports[ty];
        if let Some(i) = p.out_vrs.iter().position(|v| *v == vr) {
            return p.out_slots[i];
        }
        let slot = self.values.len();
        self.values.push(0.0);
        p.out_vrs.push(vr);
        p.out_slots.push(slot);
        p.out_mods.push(Modifier::None);
        p.out_buf.push(0.0);
        slot
    }

    /// Done adding ports.
    pub fn finish(&mut self) {
        for node in &mut self.nodes {
            node.finish();
        }
    }

    /// Find `instance.variable` in a dotted name: the longest instance name that prefixes it
    /// (instance names may contain dots too).
    pub fn split(&self, full: &str) -> Option<(usize, String)> {
        full.match_indices('.').rev().find_map(|(at, _)| self.index(&full[..at]).map(|i| (i, full[at + 1..].to_string())))
    }
}

fn article(word: &str) -> &'static str {
    if word.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    }
}

/// A parameter value as the number the master passes (enumeration items by name resolved).
pub fn parameter_number(var: &VarInfo, instance: &Instance, value: &ParameterValue) -> Result<f64, String> {
    Ok(match value {
        ParameterValue::Real(r) => *r,
        ParameterValue::Integer(i) => *i as f64,
        ParameterValue::Boolean(b) => *b as u8 as f64,
        ParameterValue::Enumeration(name) | ParameterValue::String(name) => match instance.fmu.info.enumeration(var) {
            Some(e) => e.value_of(name).ok_or_else(|| format!("\"{name}\" is not an item of {} ({})", e.name, e.listing()))? as f64,
            None if var.ty == VarType::Other => return Err(format!("{} parameters are not supported", var.type_name)),
            None if var.ty == VarType::Boolean => return Err(format!("\"{name}\" is not true or false ({} is Boolean)", var.name)),
            None => return Err(format!("\"{name}\" is not a number ({} is {})", var.name, var.type_name)),
        },
    })
}

/// Set every component's parameter bindings, then the user's overrides (`--set`), in the
/// instantiated state. A binding's error names the SSD line, an override's the `--set`.
pub fn apply_parameters(system: &System, nodes: &mut [Node]) -> Result<(), Error> {
    for (c, node) in system.components.iter().zip(nodes.iter_mut()) {
        let binding = |message: String| Error::System { file: system.file.display().to_string(), line: Some(c.line), message };
        let info = node.instance.fmu.info.clone();
        for (name, value) in &c.parameters {
            let v = info.variable(name).ok_or_else(|| {
                binding(format!("component \"{}\": parameter binding names \"{name}\", which {} does not have", c.name, info.model_name))
            })?;
            let number = parameter_number(v, &node.instance, value).map_err(|m| binding(format!("{}.{name}: {m}", c.name)))?;
            set_one(&mut node.instance, v.vr, v.ty, number).map_err(|e| binding(format!("setting {}.{name} = {number}: {e}", c.name)))?;
        }
        for (name, value) in &c.overrides {
            let set = |message: String| Error::Settings(format!("--set {}.{name}: {message}", c.name));
            let v = info.variable(name).ok_or_else(|| set(format!("{} has no variable \"{name}\"", info.model_name)))?;
            let number = parameter_number(v, &node.instance, value).map_err(set)?;
            set_one(&mut node.instance, v.vr, v.ty, number).map_err(|e| set(e.to_string()))?;
        }
    }
    Ok(())
}

/// `value` as an Int32, or why it is not one (a fraction is rounded, not refused).
fn int32(value: f64) -> Result<i32, String> {
    let r = value.round();
    if r >= i32::MIN as f64 && r <= i32::MAX as f64 {
        Ok(r as i32)
    } else {
        Err(format!("{value} is outside the Int32 range"))
    }
}

/// `value` as an Int64, or why it is not one.
fn int64(value: f64) -> Result<i64, String> {
    let r = value.round();
    // 2^63 is the first double past i64::MAX.
    if (-9.223_372_036_854_776e18..9.223_372_036_854_776e18).contains(&r) {
        Ok(r as i64)
    } else {
        Err(format!("{value} is outside the Int64 range"))
    }
}

pub fn set_one(instance: &mut Instance, vr: u32, ty: VarType, value: f64) -> Result<(), Error> {
    let range = |m: String| Error::Settings(format!("instance \"{}\", value reference {vr}: {m}", instance.name));
    match ty {
        VarType::Real => instance.set_real(&[vr], &[value]),
        VarType::Integer => {
            let v = int32(value).map_err(range)?;
            instance.set_integer(&[vr], &[v])
        }
        VarType::Enumeration => {
            let v = int64(value).map_err(range)?;
            instance.set_enumeration(&[vr], &[v])
        }
        VarType::Boolean => instance.set_boolean(&[vr], &[value != 0.0]),
        VarType::Other => Err(Error::Unsupported {
            instance: instance.name.clone(),
            what: format!("value reference {vr} has a type the harness cannot set"),
        }),
    }
}

pub fn get_one(instance: &mut Instance, vr: u32, ty: VarType) -> Result<f64, Error> {
    match ty {
        VarType::Real => {
            let mut v = [0.0];
            instance.get_real(&[vr], &mut v)?;
            Ok(v[0])
        }
        VarType::Integer => {
            let mut v = [0];
            instance.get_integer(&[vr], &mut v)?;
            Ok(v[0] as f64)
        }
        VarType::Enumeration => {
            let mut v = [0];
            instance.get_enumeration(&[vr], &mut v)?;
            Ok(v[0] as f64)
        }
        VarType::Boolean => {
            let mut v = [false];
            instance.get_boolean(&[vr], &mut v)?;
            Ok(v[0] as u8 as f64)
        }
        VarType::Other => Err(Error::Unsupported {
            instance: instance.name.clone(),
            what: format!("value reference {vr} has a type the harness cannot get"),
        }),
    }
}
