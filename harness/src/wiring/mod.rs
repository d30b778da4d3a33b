//! A system resolved for stepping.
//!
//! Every published output value (each element of an array) has a slot in `values`, an f64,
//! which holds every FMI type but three exactly: Float64, Float32, the integers up to 32 bits,
//! Boolean (0/1) and enumerations. Int64 and UInt64 (which f64 would round past 2^53), String
//! and Binary outputs have their slot in `exact` instead, and the 64-bit integers an f64 shadow
//! in `values` too, read only by a connection that transforms them. Every input knows the slot
//! it reads (with its linear transformation) and the modifier a scenario put on it. Per
//! component and type, inputs are set and outputs got in one call each, through buffers
//! allocated here, before the first step.

use crate::loading::{Causality, Instance, ModelInfo, Value, VarInfo, VarType};
use crate::system::System;
use crate::units::Unit;
use crate::Error;
use inputs::Inputs;
pub use parameters::{apply_parameters, get_one, hex_bytes, parameter_value, set_one};

mod inputs;
mod parameters;

/// What a scenario event does to a number.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Modifier {
    #[default]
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

/// What a scenario event does to an exact value (Int64, UInt64, String, Binary).
#[derive(Clone, Debug, Default, PartialEq)]
pub enum ExactModifier {
    #[default]
    None,
    Override(Value),
    Bias(f64),
}

impl ExactModifier {
    /// `raw` modified, into `out` (whose buffer is reused).
    pub fn apply_to(&self, raw: &Value, out: &mut Value) {
        match self {
            ExactModifier::None => out.clone_from(raw),
            ExactModifier::Override(v) => out.clone_from(v),
            ExactModifier::Bias(b) => {
                *out = match raw {
                    // A whole bias keeps every digit; a fraction goes through f64.
                    Value::Integer(i) if b.fract() == 0.0 && b.abs() < 1e30 => Value::Integer(i + *b as i128),
                    other => Value::Integer((other.number().unwrap_or(0.0) + b).round() as i128),
                }
            }
        }
    }
}

/// Where a connected number input reads: `factor · values[slot] + offset`.
#[derive(Clone, Copy, Debug)]
pub struct Source {
    pub slot: usize,
    pub factor: f64,
    pub offset: f64,
}

/// Where a connected exact input reads: the same type's exact slot, or (through a
/// transformation) a number slot.
#[derive(Clone, Copy, Debug)]
pub enum ExactSource {
    Same(usize),
    Number(Source),
}

/// Whether a type's values live in `exact` rather than `values`.
pub fn is_exact(ty: VarType) -> bool {
    matches!(ty, VarType::Int64 | VarType::UInt64 | VarType::String | VarType::Binary)
}

/// The inputs and outputs of one type of one component. Variables are listed once each; their
/// values (one per array element) are the per-value vectors, variable i's from `first[i]`.
pub struct Ports<T, S, M> {
    pub ty: Option<VarType>,
    pub in_vrs: Vec<u32>,
    in_first: Vec<usize>,
    /// Where each input value comes from, its base value and modifier, and whether the FMU
    /// holds the values the port last gave (`inputs.rs`: only a change that drops that can
    /// touch them).
    inputs: Inputs<T, S, M>,
    pub in_buf: Vec<T>,
    pub out_vrs: Vec<u32>,
    out_first: Vec<usize>,
    /// The slot of each output value (contiguous per variable).
    pub out_slots: Vec<usize>,
    pub out_mods: Vec<M>,
    pub out_buf: Vec<T>,
    /// Int64/UInt64 outputs: each value's f64 shadow slot.
    shadows: Vec<usize>,
}

/// Each variable's value range, from the first value of each (`first`) and the count of all.
fn ranges<'a>(vrs: &'a [u32], first: &'a [usize], len: usize) -> impl Iterator<Item = (u32, std::ops::Range<usize>)> + 'a {
    let ends = first.iter().skip(1).copied().chain(std::iter::once(len));
    vrs.iter().zip(first.iter().zip(ends)).map(|(vr, (a, b))| (*vr, *a..b))
}

/// Ports of the types `values` holds.
pub type NumberPorts = Ports<f64, Source, Modifier>;
/// Ports of the types `exact` holds.
pub type ExactPorts = Ports<Value, ExactSource, ExactModifier>;

impl<T: Clone + Default, S: Copy, M: Clone + Default> Ports<T, S, M> {
    fn of(ty: VarType) -> Self {
        Ports {
            ty: Some(ty),
            in_vrs: vec![],
            in_first: vec![],
            inputs: Inputs::default(),
            in_buf: vec![],
            out_vrs: vec![],
            out_first: vec![],
            out_slots: vec![],
            out_mods: vec![],
            out_buf: vec![],
            shadows: vec![],
        }
    }

    /// The index of the first value of input `vr` (of `count` values), added unconnected if
    /// it is not there yet.
    pub fn input(&mut self, vr: u32, count: usize) -> usize {
        if let Some(i) = self.in_vrs.iter().position(|x| *x == vr) {
            return self.in_first[i];
        }
        let first = self.inputs.count();
        self.in_vrs.push(vr);
        self.in_first.push(first);
        let c = self.inputs.change();
        c.sources.resize(first + count, None);
        c.base.resize(first + count, T::default());
        c.mods.resize(first + count, M::default());
        self.in_buf.resize(first + count, T::default());
        first
    }

    /// Connect the input values from `first` on; whether any was connected already.
    fn connect(&mut self, first: usize, sources: impl Iterator<Item = S>) -> bool {
        let mut already = false;
        for (slot, source) in self.inputs.change().sources[first..].iter_mut().zip(sources) {
            already |= slot.replace(source).is_some();
        }
        already
    }

    /// The index of the first value of output `vr`, if it is published.
    pub fn output(&self, vr: u32) -> Option<usize> {
        self.out_vrs.iter().position(|x| *x == vr).map(|i| self.out_first[i])
    }

    fn add_output(&mut self, vr: u32, first_slot: usize, count: usize) -> usize {
        let first = self.out_slots.len();
        self.out_vrs.push(vr);
        self.out_first.push(first);
        self.out_slots.extend(first_slot..first_slot + count);
        self.out_mods.resize(first + count, M::default());
        self.out_buf.resize(first + count, T::default());
        first
    }

    /// The variable an input value belongs to (for messages).
    fn input_vr(&self, value: usize) -> u32 {
        self.in_vrs[self.in_first.partition_point(|f| *f <= value).saturating_sub(1)]
    }

    fn output_vr(&self, value: usize) -> u32 {
        self.out_vrs[self.out_first.partition_point(|f| *f <= value).saturating_sub(1)]
    }

    /// The value ranges of the inputs, variable by variable.
    fn input_ranges(&self) -> impl Iterator<Item = (u32, std::ops::Range<usize>)> + '_ {
        ranges(&self.in_vrs, &self.in_first, self.inputs.count())
    }

    /// The value ranges of the outputs, variable by variable.
    fn output_ranges(&self) -> impl Iterator<Item = (u32, std::ops::Range<usize>)> + '_ {
        ranges(&self.out_vrs, &self.out_first, self.out_slots.len())
    }

    fn is_empty(&self) -> bool {
        self.in_vrs.is_empty() && self.out_vrs.is_empty()
    }

    /// A scenario's change of input values `first..first + count`.
    pub fn set_modifiers(&mut self, first: usize, count: usize, modifier: &M) {
        self.inputs.change().mods[first..first + count].fill(modifier.clone());
    }

    /// The values unconnected inputs `range` keep (the FMU's own, read in initialization mode).
    fn set_base(&mut self, range: std::ops::Range<usize>) -> &mut [T] {
        &mut self.inputs.change().base[range]
    }

    fn clear_modifiers(&mut self) {
        self.inputs.change().mods.iter_mut().chain(self.out_mods.iter_mut()).for_each(|m| *m = Default::default());
    }

    fn save(&self) -> SavedPorts<T, M> {
        SavedPorts {
            base: self.inputs.base().to_vec(),
            out_buf: self.out_buf.clone(),
            in_mods: self.inputs.mods().to_vec(),
            out_mods: self.out_mods.clone(),
        }
    }

    /// Whether the saved values fit these ports (a scenario resolved since may have added some).
    fn load(&mut self, saved: &SavedPorts<T, M>) -> bool {
        let fits = saved.base.len() == self.inputs.base().len() && saved.out_buf.len() == self.out_buf.len();
        // The FMU's state was set: its inputs may have moved under the port.
        self.inputs.forget();
        if fits {
            let c = self.inputs.change();
            c.base.clone_from(&saved.base);
            c.mods.clone_from(&saved.in_mods);
            self.out_buf.clone_from(&saved.out_buf);
            self.out_mods.clone_from(&saved.out_mods);
        }
        fits
    }
}

/// What ports hold from one step to the next besides the FMU: the unconnected inputs' values,
/// the outputs last got (raw), the scenario's modifiers.
#[derive(Clone, Debug)]
struct SavedPorts<T, M> {
    base: Vec<T>,
    out_buf: Vec<T>,
    in_mods: Vec<M>,
    out_mods: Vec<M>,
}

/// A node's side of a fork (see [`Node::save`]).
#[derive(Clone, Debug)]
pub struct SavedNode {
    numbers: Vec<SavedPorts<f64, Modifier>>,
    exact: Vec<SavedPorts<Value, ExactModifier>>,
}

impl NumberPorts {
    /// The value input value `i` is given: its source (or base) with its modifier.
    #[inline]
    pub fn input_value(&self, i: usize, values: &[f64]) -> f64 {
        let raw = match self.inputs.sources()[i] {
            Some(s) => values[s.slot] * s.factor + s.offset,
            None => self.inputs.base()[i],
        };
        self.inputs.mods()[i].apply(raw)
    }

    /// Compute every input value into `in_buf`, fitted to the type by `fit`; with `TRACK`,
    /// whether any changed.
    #[inline(always)]
    fn fill<const TRACK: bool>(&mut self, values: &[f64], fit: impl Fn(f64) -> Result<f64, String>) -> Result<bool, (usize, String)> {
        let mut changed = false;
        let (sources, base, mods) = (self.inputs.sources(), self.inputs.base(), self.inputs.mods());
        for (i, (source, modifier)) in sources.iter().zip(mods).enumerate() {
            let raw = match source {
                Some(s) => values[s.slot] * s.factor + s.offset,
                None => base[i],
            };
            let v = fit(modifier.apply(raw)).map_err(|m| (i, m))?;
            if TRACK {
                changed |= v.to_bits() != self.in_buf[i].to_bits();
            }
            self.in_buf[i] = v;
        }
        Ok(changed)
    }
}

impl ExactPorts {
    /// The f64 shadow of exact output slot `slot` (Int64 and UInt64 have one).
    pub fn shadow(&self, slot: usize) -> Option<usize> {
        self.out_slots.iter().position(|s| *s == slot).and_then(|i| self.shadows.get(i)).copied()
    }

    /// The value exact input value `i` is given (into `out`).
    pub fn input_value(&self, i: usize, values: &[f64], exact: &[Value], out: &mut Value) -> Result<(), String> {
        let ty = self.ty.unwrap_or(VarType::Int64);
        let converted;
        let source: &Value = match self.inputs.sources()[i] {
            Some(ExactSource::Same(slot)) => &exact[slot],
            Some(ExactSource::Number(s)) => {
                converted = integer_value(ty, values[s.slot] * s.factor + s.offset)?;
                &converted
            }
            None => &self.inputs.base()[i],
        };
        self.inputs.mods()[i].apply_to(source, out);
        if let Value::Integer(v) = out {
            check_range(ty, *v)?;
        }
        Ok(())
    }
}

/// A number as a value of integer type `ty` (rounded), or why it is not one.
fn integer_value(ty: VarType, x: f64) -> Result<Value, String> {
    if !x.is_finite() {
        return Err(format!("{x} is not a whole number"));
    }
    let v = x.round() as i128;
    check_range(ty, v)?;
    Ok(Value::Integer(v))
}

fn check_range(ty: VarType, v: i128) -> Result<(), String> {
    match ty.integer_range() {
        Some((lo, hi)) if v < lo || v > hi => Err(format!("{v} is outside the {} range {lo}..={hi}", ty.name())),
        _ => Ok(()),
    }
}

/// A number as the type `ty` takes it: Float32 in range, integers rounded and in range,
/// Booleans 0 or 1. A fraction given to an integer is rounded, not refused.
pub fn fit(ty: VarType, x: f64) -> Result<f64, String> {
    match ty {
        VarType::Real => Ok(x),
        VarType::Float32 if x.is_finite() && x.abs() > f32::MAX as f64 => Err(format!("{x} is outside the Float32 range")),
        VarType::Float32 => Ok(x as f32 as f64),
        VarType::Boolean => Ok((x != 0.0) as u8 as f64),
        // The common case, a whole number in range, as it is: the same number that rounding
        // through i128 gives (below 2^53 every whole f64 and every range end is exact).
        // (+ 0.0: a negative zero becomes 0, as rounding makes it.)
        _ if x.fract() == 0.0 && x.abs() < 9007199254740992.0 && in_range(ty, x) => Ok(x + 0.0),
        _ => match integer_value(ty, x)? {
            Value::Integer(v) => Ok(v as f64),
            _ => unreachable!("integer_value gives integers"),
        },
    }
}

/// Whether the whole number `x` (|x| < 2^53) is within the range of integer type `ty`.
fn in_range(ty: VarType, x: f64) -> bool {
    ty.integer_range().is_some_and(|(lo, hi)| lo as f64 <= x && x <= hi as f64)
}

/// The index of the ports of type `ty` in `ports`, created on first use.
fn port_of<T: Clone + Default, S: Copy, M: Clone + Default>(ports: &mut Vec<Ports<T, S, M>>, ty: VarType) -> usize {
    ports.iter().position(|p| p.ty == Some(ty)).unwrap_or_else(|| {
        ports.push(Ports::of(ty));
        ports.len() - 1
    })
}

/// One component: its instance, rate and ports by type (`ports[0]` is Float64).
pub struct Node {
    pub instance: Instance,
    pub rate: u64,
    pub ports: Vec<NumberPorts>,
    pub exact_ports: Vec<ExactPorts>,
    /// Let NaN and infinite outputs through instead of stopping the run.
    pub allow_non_finite: bool,
    /// The Float64 outputs a step reads when the others are read only at the observer's rows
    /// ([`Network::plan_reads`]); `None`: every one, at every step.
    step_reads: Option<StepReads>,
}

/// Float64 outputs that something reads between rows (an input, a condition), of a node whose
/// other published Float64 outputs only an observer reads.
#[derive(Clone, Debug, Default)]
struct StepReads {
    vrs: Vec<u32>,
    /// Each value's index among the port's outputs.
    values: Vec<usize>,
    buf: Vec<f64>,
}

impl Node {
    pub fn new(instance: Instance, rate: u64) -> Node {
        Node { instance, rate, ports: vec![NumberPorts::of(VarType::Real)], exact_ports: vec![], allow_non_finite: false, step_reads: None }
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

    /// The number ports of type `ty` (index), created on first use.
    pub fn number_port(&mut self, ty: VarType) -> usize {
        port_of(&mut self.ports, ty)
    }

    /// The exact ports of type `ty` (index), created on first use.
    pub fn exact_port(&mut self, ty: VarType) -> usize {
        port_of(&mut self.exact_ports, ty)
    }

    fn variable_name(&self, vr: u32, causality: Causality) -> String {
        let info = &self.instance.info;
        info.variables.iter().find(|v| v.vr == vr && v.causality == causality).map_or_else(|| format!("#{vr}"), |v| v.name.clone())
    }

    fn bad_input(&self, what: &str, vr: u32, message: String) -> Error {
        Error::Algorithm {
            time: None,
            message: format!("instance \"{}\": {what} \"{}\": {message}", self.instance.name, self.variable_name(vr, Causality::Input)),
        }
    }

    /// Set the inputs of a type other than Float64 (out of the hot path).
    #[cold]
    #[inline(never)]
    fn set_other_numbers<const TRACK: bool>(&mut self, port: usize, values: &[f64]) -> Result<bool, Error> {
        let p = &mut self.ports[port];
        if p.inputs.held() {
            return Ok(false);
        }
        let ty = p.ty.unwrap_or(VarType::Real);
        let changed = match p.fill::<true>(values, |x| fit(ty, x)) {
            Ok(c) => c,
            Err((i, m)) => {
                let vr = self.ports[port].input_vr(i);
                return Err(self.bad_input("input", vr, m));
            }
        };
        let p = &mut self.ports[port];
        self.instance.set_numbers(ty, &p.in_vrs, &p.in_buf)?;
        p.inputs.given();
        Ok(TRACK && changed)
    }

    #[cold]
    #[inline(never)]
    fn set_exact<const TRACK: bool>(&mut self, values: &[f64], exact: &[Value]) -> Result<bool, Error> {
        let mut changed = false;
        for port in 0..self.exact_ports.len() {
            let p = &mut self.exact_ports[port];
            if p.in_vrs.is_empty() {
                continue;
            }
            let mut buf = std::mem::take(&mut p.in_buf);
            let mut failed = None;
            for (i, slot) in buf.iter_mut().enumerate() {
                let before = TRACK.then(|| slot.clone());
                if let Err(m) = p.input_value(i, values, exact, slot) {
                    failed = Some((p.input_vr(i), m));
                    break;
                }
                changed |= before.is_some_and(|b| b != *slot);
            }
            p.in_buf = buf;
            if let Some((vr, m)) = failed {
                return Err(self.bad_input("input", vr, m));
            }
            let p = &self.exact_ports[port];
            let ty = p.ty.unwrap_or(VarType::String);
            self.instance.set_values(ty, &p.in_vrs, &p.in_buf)?;
        }
        Ok(changed)
    }

    /// Set every input from the published values. With `TRACK`, returns whether any input
    /// changed (initialization); stepping does not need to know.
    #[inline(always)]
    pub fn set_inputs<const TRACK: bool>(&mut self, values: &[f64], exact: &[Value]) -> Result<bool, Error> {
        let mut changed = false;
        // The hot path: Float64, which needs no fitting.
        let p = &mut self.ports[0];
        if !p.in_vrs.is_empty() {
            changed |= p.fill::<TRACK>(values, Ok).unwrap_or_default();
            self.instance.set_real(&p.in_vrs, &p.in_buf)?;
        }
        for port in 1..self.ports.len() {
            if !self.ports[port].in_vrs.is_empty() {
                changed |= self.set_other_numbers::<TRACK>(port, values)?;
            }
        }
        if !self.exact_ports.is_empty() {
            changed |= self.set_exact::<TRACK>(values, exact)?;
        }
        Ok(changed)
    }

    /// A NaN or infinite output stops the run, naming who produced it.
    #[cold]
    #[inline(never)]
    fn non_finite(&self, port: usize, value: usize) -> Error {
        let p = &self.ports[port];
        let vr = p.output_vr(value);
        let first = p.output(vr).unwrap_or(value);
        let name = self.variable_name(vr, Causality::Output);
        let info = &self.instance.info;
        let element = match info.variables.iter().find(|v| v.vr == vr && v.is_array()) {
            Some(v) => element_name(info, v, value - first),
            None => name,
        };
        Error::NonFinite { instance: self.instance.name.clone(), variable: element, value: p.out_buf[value], time: None }
    }

    #[cold]
    #[inline(never)]
    fn get_other(&mut self, values: &mut [f64], exact: &mut [Value]) -> Result<(), Error> {
        for port in 1..self.ports.len() {
            let p = &mut self.ports[port];
            if p.out_vrs.is_empty() {
                continue;
            }
            let ty = p.ty.unwrap_or(VarType::Real);
            self.instance.get_numbers(ty, &p.out_vrs, &mut p.out_buf)?;
            if ty == VarType::Float32 && !self.allow_non_finite {
                if let Some(i) = p.out_buf.iter().position(|x| !x.is_finite()) {
                    return Err(self.non_finite(port, i));
                }
            }
            let p = &self.ports[port];
            for ((slot, modifier), raw) in p.out_slots.iter().zip(&p.out_mods).zip(&p.out_buf) {
                values[*slot] = modifier.apply(*raw);
            }
        }
        for p in &mut self.exact_ports {
            if p.out_vrs.is_empty() {
                continue;
            }
            let ty = p.ty.unwrap_or(VarType::String);
            self.instance.get_values(ty, &p.out_vrs, &mut p.out_buf)?;
            for (i, (slot, modifier)) in p.out_slots.iter().zip(&p.out_mods).enumerate() {
                modifier.apply_to(&p.out_buf[i], &mut exact[*slot]);
                if let Some(shadow) = p.shadows.get(i) {
                    values[*shadow] = exact[*slot].number().unwrap_or(f64::NAN);
                }
            }
        }
        Ok(())
    }

    /// Read every published Float64 output into `values`.
    #[inline(always)]
    fn get_float64(&mut self, values: &mut [f64]) -> Result<(), Error> {
        let p = &mut self.ports[0];
        if !p.out_vrs.is_empty() {
            self.instance.get_real(&p.out_vrs, &mut p.out_buf)?;
            let p = &self.ports[0];
            for (i, ((slot, modifier), raw)) in p.out_slots.iter().zip(&p.out_mods).zip(&p.out_buf).enumerate() {
                if !raw.is_finite() && !self.allow_non_finite {
                    return Err(self.non_finite(0, i));
                }
                values[*slot] = modifier.apply(*raw);
            }
        }
        Ok(())
    }

    /// Read the Float64 outputs of [`Node::step_reads`] into `values`.
    fn get_step_reads(&mut self, values: &mut [f64]) -> Result<(), Error> {
        let Some(r) = &mut self.step_reads else { return Ok(()) };
        self.instance.get_real(&r.vrs, &mut r.buf)?;
        let p = &mut self.ports[0];
        let mut failed = None;
        for (&i, &raw) in r.values.iter().zip(&r.buf) {
            p.out_buf[i] = raw;
            if !raw.is_finite() && !self.allow_non_finite {
                failed = Some(i);
                break;
            }
            values[p.out_slots[i]] = p.out_mods[i].apply(raw);
        }
        failed.map_or(Ok(()), |i| Err(self.non_finite(0, i)))
    }

    /// Read the published outputs a step reads into `values` and `exact`: every one, or
    /// those [`Network::plan_reads`] left to it.
    #[inline(always)]
    pub fn get_outputs(&mut self, values: &mut [f64], exact: &mut [Value]) -> Result<(), Error> {
        match &self.step_reads {
            None => self.get_float64(values)?,
            // A chain's last link: nothing to read until the row.
            Some(r) if r.vrs.is_empty() => {}
            Some(_) => self.get_step_reads(values)?,
        }
        if self.ports.len() > 1 || !self.exact_ports.is_empty() {
            self.get_other(values, exact)?;
        }
        Ok(())
    }

    /// Read the Float64 outputs that steps leave to the observer's rows (none unless
    /// [`Network::plan_reads`] left some).
    pub fn read_row(&mut self, values: &mut [f64]) -> Result<(), Error> {
        if self.step_reads.is_some() {
            self.get_float64(values)?;
        }
        Ok(())
    }

    /// How many Float64 values a step reads, when not every published one.
    pub fn step_reads(&self) -> Option<usize> {
        self.step_reads.as_ref().map(|r| r.values.len())
    }

    /// Let steps read only the Float64 outputs whose slot `stepped` marks (`lazy`), or every
    /// one. A node of another rate reads all: between its step ends, the FMU is already past
    /// what it published.
    fn plan_reads(&mut self, lazy: bool, stepped: &[bool]) {
        let p = &self.ports[0];
        let mut reads = self.step_reads.take().unwrap_or_default();
        reads.vrs.clear();
        reads.values.clear();
        for (vr, range) in p.output_ranges() {
            if range.clone().any(|i| stepped[p.out_slots[i]]) {
                reads.vrs.push(vr);
                reads.values.extend(range);
            }
        }
        if lazy && self.rate == 1 && reads.values.len() < p.out_slots.len() {
            reads.buf.resize(reads.values.len(), 0.0);
            self.step_reads = Some(reads);
        }
    }

    /// Keep every unconnected input at the value the FMU has now (its start value or a
    /// parameter binding's): called in initialization mode.
    pub fn read_bases(&mut self) -> Result<(), Error> {
        for p in &mut self.ports {
            let ty = p.ty.unwrap_or(VarType::Real);
            let ranges: Vec<_> = p.input_ranges().collect();
            for (vr, range) in ranges {
                if p.inputs.sources()[range.clone()].iter().any(Option::is_none) {
                    self.instance.get_numbers(ty, &[vr], p.set_base(range))?;
                }
            }
        }
        for p in &mut self.exact_ports {
            let ty = p.ty.unwrap_or(VarType::String);
            let ranges: Vec<_> = p.input_ranges().collect();
            for (vr, range) in ranges {
                if p.inputs.sources()[range.clone()].iter().any(Option::is_none) {
                    self.instance.get_values(ty, &[vr], p.set_base(range))?;
                }
            }
        }
        Ok(())
    }

    /// What the master keeps of this node between steps (the FMU's own state is saved apart).
    pub fn save(&self) -> SavedNode {
        SavedNode { numbers: self.ports.iter().map(Ports::save).collect(), exact: self.exact_ports.iter().map(Ports::save).collect() }
    }

    /// Bring back what [`Node::save`] kept; false (nothing changed) when the ports are no longer
    /// those saved.
    pub fn load(&mut self, saved: &SavedNode) -> bool {
        let fits = saved.numbers.len() == self.ports.len() && saved.exact.len() == self.exact_ports.len();
        fits && self.ports.iter_mut().zip(&saved.numbers).all(|(p, s)| p.load(s))
            && self.exact_ports.iter_mut().zip(&saved.exact).all(|(p, s)| p.load(s))
    }

    /// Forget the inputs last given (a new run compares against nothing).
    pub fn clear_inputs(&mut self) {
        self.ports.iter_mut().for_each(|p| {
            p.in_buf.iter_mut().for_each(|v| *v = f64::NAN);
            // A reset: the FMU's inputs are its starts again.
            p.inputs.forget();
        });
        self.exact_ports.iter_mut().for_each(|p| p.in_buf.iter_mut().for_each(|v| *v = Value::Number(f64::NAN)));
    }

    /// Drop every scenario modifier (a new run starts without the last run's overrides).
    pub fn clear_modifiers(&mut self) {
        self.ports.iter_mut().for_each(Ports::clear_modifiers);
        self.exact_ports.iter_mut().for_each(Ports::clear_modifiers);
    }

    /// The names of the inputs (for messages).
    pub fn input_names(&self) -> Vec<String> {
        let vrs = self.ports.iter().flat_map(|p| &p.in_vrs).chain(self.exact_ports.iter().flat_map(|p| &p.in_vrs));
        vrs.map(|vr| self.variable_name(*vr, Causality::Input)).collect()
    }

    /// Drop the port types nobody uses (but Float64's, the hot path's).
    fn finish(&mut self) {
        let mut first = true;
        self.ports.retain(|p| std::mem::take(&mut first) || !p.is_empty());
        self.exact_ports.retain(|p| !p.is_empty());
    }
}

/// A variable or one element of it, as a name resolves: `y` (all its values) or `y[2]`.
#[derive(Clone, Debug)]
pub struct Target {
    pub var: VarInfo,
    /// Which values: the first (0-based) and how many.
    pub first: usize,
    pub count: usize,
    /// Values the whole variable has.
    pub total: usize,
}

/// Resolve `name` against a model: a variable's own name (FMI 2.0 structured names such as
/// `y[2]` are variables of their own), else `array[i]` or `array[i,j]` (1-based, row-major:
/// the fmi-cross-check rules' and FMI 2.0 structured naming's convention).
/// `owner` names the model in messages (the instance, or the model's name).
pub fn resolve(info: &ModelInfo, owner: &str, name: &str) -> Result<Target, String> {
    let total_of = |v: &VarInfo| info.element_count(v);
    if let Some(v) = info.variable(name) {
        let total = total_of(v)?;
        return Ok(Target { var: v.clone(), first: 0, count: total, total });
    }
    let no = || format!("{owner} has no variable \"{name}\"");
    let (base, rest) = name.split_once('[').ok_or_else(no)?;
    let indices = rest.strip_suffix(']').ok_or_else(no)?;
    let v = info.variable(base).filter(|v| v.is_array()).ok_or_else(no)?;
    let sizes = dimension_sizes(info, v)?;
    let index: Vec<usize> = indices.split(',').map(|s| s.trim().parse::<usize>()).collect::<Result<_, _>>().map_err(|_| no())?;
    if index.len() != sizes.len() || index.iter().zip(&sizes).any(|(i, n)| *i == 0 || i > n) {
        let shape: Vec<String> = sizes.iter().map(|n| format!("1..={n}")).collect();
        return Err(format!("{name}: {base} has indices [{}]", shape.join(",")));
    }
    let first = index.iter().zip(&sizes).fold(0, |acc, (i, n)| acc * n + (i - 1));
    Ok(Target { var: v.clone(), first, count: 1, total: total_of(v)? })
}

fn dimension_sizes(info: &ModelInfo, v: &VarInfo) -> Result<Vec<usize>, String> {
    v.dimensions.iter().map(|d| info.element_count(&VarInfo { dimensions: vec![*d], ..v.clone() })).collect()
}

/// The name of element `index` (0-based, row-major) of array `v`: `y[1]`, `A[2,1]`.
pub fn element_name(info: &ModelInfo, v: &VarInfo, index: usize) -> String {
    let sizes = dimension_sizes(info, v).unwrap_or_default();
    let mut rest = index;
    let mut parts = vec![0; sizes.len()];
    for (part, n) in parts.iter_mut().zip(&sizes).rev() {
        *part = rest % n.max(&1) + 1;
        rest /= n.max(&1);
    }
    let parts: Vec<String> = parts.iter().map(|p| p.to_string()).collect();
    format!("{}[{}]", v.name, parts.join(","))
}

/// The system's components and the published values they exchange.
pub struct Network {
    pub nodes: Vec<Node>,
    pub names: Vec<String>,
    by_name: std::collections::HashMap<String, usize>,
    /// One number per published output value.
    pub values: Vec<f64>,
    /// One exact value per published Int64, UInt64, String or Binary output value.
    pub exact: Vec<Value>,
    /// Slots read between the observer's rows other than by inputs: conditions'. (An event
    /// log watches discrete types, which steps always read.)
    read_between_rows: Vec<usize>,
    /// Some node leaves outputs to the rows ([`Network::plan_reads`]).
    rows_read: bool,
}

fn article(word: &str) -> &'static str {
    if word.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    }
}

/// The unit of one end of a connection, with its definition (the SSD's, else the FMU's), if
/// any: the FMU variable's, else its SSD connector's. A connector that names another unit of the
/// same quantity changes nothing (converting to it and back composes to the FMU's own unit);
/// one of another quantity is an error.
fn end_unit<'a>(
    system: &'a System,
    network: &'a Network,
    node: usize,
    var: &'a VarInfo,
) -> Result<Option<(&'a str, Option<&'a Unit>)>, String> {
    let component = &system.components[node];
    let declared = component.connector_units.iter().find(|(n, _)| *n == var.name).map(|(_, u)| u.as_str());
    let info = &network.nodes[node].instance.info;
    // The SSD's definitions come first; one that gives a unit of this FMU other factors would
    // convert its values wrongly (an SSD "m" of 1e-3 m turns m -> mm into 1e6): an error.
    for own in [declared, var.unit.as_deref()].into_iter().flatten() {
        if let (Some(ssd), Some(fmu)) = (system.units.iter().find(|u| u.name == own), info.unit(own)) {
            if !ssd.same_as(fmu) {
                return Err(format!(
                    "the SSD defines unit \"{own}\" as {}, but {}'s FMU ({}) defines it as {}: one unit, one definition",
                    ssd.definition(),
                    component.name,
                    component.path.display(),
                    fmu.definition()
                ));
            }
        }
    }
    let define = |name: &str| system.units.iter().find(|u| u.name == name).or_else(|| info.unit(name));
    let name = match (declared, var.unit.as_deref()) {
        (Some(d), Some(own)) if d != own => {
            if let (Some(connector), Some(fmu)) = (define(d), define(own)) {
                crate::units::conversion(fmu, connector)
                    .map_err(|m| format!("the SSD gives {}.{} the unit {d}, its FMU {own}: {m}", component.name, var.name))?;
            }
            own
        }
        (_, Some(unit)) | (Some(unit), None) => unit,
        (None, None) => return Ok(None),
    };
    Ok(Some((name, define(name))))
}

/// The conversion a connection makes between its ends' units (`None`: none needed, an end
/// without a unit, or a unit without a definition: then a warning); two defined units of
/// different quantities are an error.
fn unit_conversion(
    system: &System,
    network: &Network,
    from: (usize, &VarInfo),
    to: (usize, &VarInfo),
) -> Result<Option<(f64, f64)>, String> {
    let (Some((a, unit_a)), Some((b, unit_b))) = (end_unit(system, network, from.0, from.1)?, end_unit(system, network, to.0, to.1)?)
    else {
        return Ok(None);
    };
    if a == b {
        return Ok(None);
    }
    match (unit_a, unit_b) {
        (Some(ua), Some(ub)) => {
            let (f, o) = crate::units::conversion(ua, ub)?;
            let (sa, sb) = (&system.components[from.0].name, &system.components[to.0].name);
            log::info!(target: "harness", "{sa}.{} [{a}] -> {sb}.{} [{b}]: converted as {f:?} x + {o:?}", from.1.name, to.1.name);
            Ok((f != 1.0 || o != 0.0).then_some((f, o)))
        }
        _ => {
            let undefined = if unit_a.is_none() { a } else { b };
            log::warn!(
                target: "harness",
                "{}.{} [{a}] -> {}.{} [{b}]: {undefined} has no definition (FMI UnitDefinitions or the SSD's <ssd:Units>): the value passes unconverted",
                system.components[from.0].name,
                from.1.name,
                system.components[to.0].name,
                to.1.name
            );
            Ok(None)
        }
    }
}

/// Types a LinearTransformation may convert between.
fn is_arithmetic(ty: VarType) -> bool {
    ty.is_integer() || matches!(ty, VarType::Real | VarType::Float32)
}

impl Network {
    /// Resolve the system's connections against the instances (one per component, in order).
    pub fn new(system: &System, nodes: Vec<Node>) -> Result<Network, Error> {
        let names: Vec<String> = system.components.iter().map(|c| c.name.clone()).collect();
        let by_name = names.iter().enumerate().map(|(i, n)| (n.clone(), i)).collect();
        let mut network =
            Network { nodes, names, by_name, values: Vec::new(), exact: Vec::new(), read_between_rows: Vec::new(), rows_read: false };
        let sys_err = |line: usize, message: String| Error::System { file: system.file.display().to_string(), line: Some(line), message };
        for c in &system.connections {
            let (a, b) = (network.index(&c.from.0).unwrap_or(0), network.index(&c.to.0).unwrap_or(0));
            let from =
                network.target(a, &c.from.1).map_err(|m| sys_err(c.line, format!("connection from {}.{}: {m}", c.from.0, c.from.1)))?;
            let to = network.target(b, &c.to.1).map_err(|m| sys_err(c.line, format!("connection to {}.{}: {m}", c.to.0, c.to.1)))?;
            let (va, vb) = (&from.var, &to.var);
            for (v, want, end) in [(va, Causality::Output, &c.from), (vb, Causality::Input, &c.to)] {
                if v.causality != want {
                    return Err(sys_err(
                        c.line,
                        format!(
                            "{}.{} is {} {}, not {} {want}",
                            end.0,
                            end.1,
                            article(v.causality.as_str()),
                            v.causality,
                            article(want.as_str())
                        ),
                    ));
                }
            }
            let mismatch =
                || format!("type mismatch: {}.{} is {}, {}.{} is {}", c.from.0, c.from.1, va.type_name, c.to.0, c.to.1, vb.type_name);
            if va.ty == VarType::Other || vb.ty == VarType::Other {
                return Err(sys_err(c.line, mismatch()));
            }
            if va.ty != vb.ty {
                if !(is_arithmetic(va.ty) && is_arithmetic(vb.ty)) {
                    return Err(sys_err(c.line, mismatch()));
                }
                if !c.transformed {
                    return Err(sys_err(
                        c.line,
                        format!("{}; numbers of different types connect only through an explicit LinearTransformation", mismatch()),
                    ));
                }
            } else if c.transformed && !is_arithmetic(va.ty) {
                return Err(sys_err(c.line, format!("a LinearTransformation does not apply to {} connections", va.type_name)));
            }
            if from.count != to.count {
                return Err(sys_err(
                    c.line,
                    format!(
                        "{}.{} has {} values, {}.{} has {}: connect them whole or element by element",
                        c.from.0, c.from.1, from.count, c.to.0, c.to.1, to.count
                    ),
                ));
            }
            // Units convert first, then the LinearTransformation applies.
            let converted = unit_conversion(system, &network, (a, va), (b, vb))
                .map_err(|m| sys_err(c.line, format!("connection from {}.{} to {}.{}: {m}", c.from.0, c.from.1, c.to.0, c.to.1)))?;
            let (factor, offset) = match converted {
                Some((f, o)) => (c.factor * f, c.factor * o + c.offset),
                None => (c.factor, c.offset),
            };
            let src_first = network.publish(a, va, from.total) + from.first;
            let linear = |slot: usize| Source { slot, factor, offset };
            let numbers: Vec<Source> = (0..to.count).map(|e| linear(network.shadow_of(a, va, src_first + e))).collect();
            let dst = &mut network.nodes[b];
            let already = if is_exact(vb.ty) {
                let port = dst.exact_port(vb.ty);
                let p = &mut dst.exact_ports[port];
                let first = p.input(vb.vr, to.total) + to.first;
                let same = va.ty == vb.ty && !c.transformed && converted.is_none();
                let sources =
                    numbers.iter().enumerate().map(|(e, n)| if same { ExactSource::Same(src_first + e) } else { ExactSource::Number(*n) });
                p.connect(first, sources)
            } else {
                let port = dst.number_port(vb.ty);
                let p = &mut dst.ports[port];
                let first = p.input(vb.vr, to.total) + to.first;
                p.connect(first, numbers.into_iter())
            };
            if already {
                return Err(sys_err(c.line, format!("{}.{} is connected twice (an input takes one source)", c.to.0, c.to.1)));
            }
        }
        Ok(network)
    }

    pub fn index(&self, name: &str) -> Option<usize> {
        self.by_name.get(name).copied()
    }

    /// The description of variable `name` of node `node` (no element syntax).
    pub fn variable(&self, node: usize, name: &str) -> Option<VarInfo> {
        self.nodes[node].instance.info.variable(name).cloned()
    }

    /// Variable or element `name` of node `node`.
    pub fn target(&self, node: usize, name: &str) -> Result<Target, String> {
        resolve(&self.nodes[node].instance.info, &self.names[node], name)
    }

    /// The node of an instance, or an error listing the instances.
    pub fn node(&self, name: &str) -> Result<usize, Error> {
        self.index(name).ok_or_else(|| Error::Settings(format!("no instance \"{name}\" (instances: {})", self.names.join(", "))))
    }

    /// Publish output `var` (of `count` values) of `node`, once: the first of its slots, in
    /// `exact` for the exact types, in `values` for the others.
    pub fn publish(&mut self, node: usize, var: &VarInfo, count: usize) -> usize {
        let n = &mut self.nodes[node];
        if is_exact(var.ty) {
            let port = n.exact_port(var.ty);
            let p = &mut n.exact_ports[port];
            if let Some(i) = p.output(var.vr) {
                return p.out_slots[i];
            }
            let first = self.exact.len();
            self.exact.resize(first + count, Value::Number(0.0));
            p.add_output(var.vr, first, count);
            if matches!(var.ty, VarType::Int64 | VarType::UInt64) {
                let shadow = self.values.len();
                self.values.resize(shadow + count, 0.0);
                p.shadows.extend(shadow..shadow + count);
            }
            first
        } else {
            let port = n.number_port(var.ty);
            let p = &mut n.ports[port];
            if let Some(i) = p.output(var.vr) {
                return p.out_slots[i];
            }
            let first = self.values.len();
            self.values.resize(first + count, 0.0);
            p.add_output(var.vr, first, count);
            first
        }
    }

    /// The number slot of published output value `slot` of `var` (its shadow for Int64 and
    /// UInt64; String and Binary have none, and are refused before this is asked).
    fn shadow_of(&self, node: usize, var: &VarInfo, slot: usize) -> usize {
        if !is_exact(var.ty) {
            return slot;
        }
        self.nodes[node].exact_ports.iter().find(|p| p.ty == Some(var.ty)).and_then(|p| p.shadow(slot)).unwrap_or(0)
    }

    /// Slot `slot` is read between the observer's rows (by a condition): steps read it.
    pub fn read_between_rows(&mut self, slot: usize) {
        self.read_between_rows.push(slot);
    }

    /// Let each step read only the Float64 outputs that something reads between the
    /// observer's rows, which come every `rows_every` ticks: an input's source or a condition.
    /// The others are read at the rows ([`Network::read_rows`]). A chain's last
    /// output, observed every 100 ticks, is then read at those ticks only, as a hand-written
    /// loop would.
    pub fn plan_reads(&mut self, rows_every: u64) {
        let mut stepped = vec![false; self.values.len()];
        for node in &self.nodes {
            for p in &node.ports {
                p.inputs.sources().iter().flatten().for_each(|s| stepped[s.slot] = true);
            }
            for p in &node.exact_ports {
                for s in p.inputs.sources().iter().flatten() {
                    if let ExactSource::Number(s) = s {
                        stepped[s.slot] = true;
                    }
                }
            }
        }
        self.read_between_rows.iter().for_each(|&slot| stepped[slot] = true);
        for node in &mut self.nodes {
            node.plan_reads(rows_every > 1, &stepped);
        }
        self.rows_read = self.nodes.iter().any(|n| n.step_reads.is_some());
    }

    /// Read what steps left to the observer's rows ([`Network::plan_reads`]).
    #[inline]
    pub fn read_rows(&mut self) -> Result<(), Error> {
        if !self.rows_read {
            return Ok(());
        }
        for node in &mut self.nodes {
            node.read_row(&mut self.values)?;
        }
        Ok(())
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_fit_their_types() {
        // The whole-number shortcut gives what rounding through i128 gives, bit for bit, at
        // and beyond every integer type's range ends.
        for ty in [VarType::Int8, VarType::UInt8, VarType::Int16, VarType::UInt16, VarType::Integer, VarType::UInt32, VarType::Int64]
            .into_iter()
            .chain([VarType::UInt64, VarType::Enumeration])
        {
            let (lo, hi) = ty.integer_range().unwrap();
            for x in [lo as f64, hi as f64, lo as f64 - 1.0, hi as f64 + 1.0, -0.0, 0.0, 1.0, -1.0, 7.0, 2f64.powi(53), -(2f64.powi(53))] {
                let slow = integer_value(ty, x).map(|v| match v {
                    Value::Integer(v) => (v as f64).to_bits(),
                    _ => unreachable!(),
                });
                assert_eq!(fit(ty, x).map(f64::to_bits), slow, "{ty:?} {x}");
            }
        }
        assert_eq!(fit(VarType::UInt8, 254.6), Ok(255.0));
        assert!(fit(VarType::UInt8, 255.6).unwrap_err().contains("outside the UInt8 range 0..=255"));
        assert!(fit(VarType::Int8, -129.0).is_err());
        assert_eq!(fit(VarType::Boolean, -2.0), Ok(1.0));
        assert_eq!(fit(VarType::Float32, 0.1), Ok(0.1f32 as f64));
        assert!(fit(VarType::Float32, 1e39).is_err());
        assert_eq!(fit(VarType::Float32, f64::NAN).map(f64::is_nan), Ok(true));
        assert!(fit(VarType::Integer, f64::INFINITY).is_err());
        assert_eq!(integer_value(VarType::UInt64, 18446744073709549568.0), Ok(Value::Integer(18446744073709549568)));
        assert!(integer_value(VarType::UInt64, -1.0).is_err());
    }

    #[test]
    fn exact_bias_keeps_every_digit() {
        let mut out = Value::Number(0.0);
        ExactModifier::Bias(1.0).apply_to(&Value::Integer(9007199254740993), &mut out);
        assert_eq!(out, Value::Integer(9007199254740994));
    }
}
