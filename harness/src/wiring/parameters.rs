//! Parameter values: an SSD binding's or a `set`'s value as the variable's type takes it, and
//! setting and getting one scalar variable of an instance.

use super::{check_range, fit, integer_value, is_exact, Node};
use crate::loading::{Instance, ModelInfo, Value, VarInfo, VarType};
use crate::system::{ParameterValue, System};
use crate::Error;

/// A parameter value as the value variable `var` takes: numbers fitted to its type, items of
/// an enumeration by name, command-line text read by the type.
pub fn parameter_value(var: &VarInfo, info: &ModelInfo, value: &ParameterValue) -> Result<Value, String> {
    let ty = var.ty;
    let not_a = |what: &str| format!("{what} is not a value of {} ({} is {})", var.name, var.name, var.type_name);
    let number = |x: f64| -> Result<Value, String> {
        match ty {
            VarType::String | VarType::Binary | VarType::Other => Err(not_a(&x.to_string())),
            VarType::Int64 | VarType::UInt64 => integer_value(ty, x),
            _ => fit(ty, x).map(Value::Number),
        }
    };
    match value {
        ParameterValue::Real(r) => number(*r),
        ParameterValue::Integer(i) => match ty {
            VarType::Int64 | VarType::UInt64 => check_range(ty, *i).map(|_| Value::Integer(*i)),
            // The harness writes an item as its value (system::written): it must be one.
            VarType::Enumeration => match info.enumeration(var) {
                Some(e) if i64::try_from(*i).ok().and_then(|v| e.name_of(v)).is_none() => {
                    Err(format!("{i} is not a value of {} ({})", e.name, e.listing()))
                }
                _ => check_range(ty, *i).map(|_| Value::Number(*i as f64)),
            },
            _ if ty.is_integer() => check_range(ty, *i).map(|_| Value::Number(*i as f64)),
            _ => number(*i as f64),
        },
        ParameterValue::Boolean(b) => number(*b as u8 as f64),
        ParameterValue::Enumeration(text) | ParameterValue::String(text) | ParameterValue::Cli(text) => {
            let cli = matches!(value, ParameterValue::Cli(_));
            match ty {
                VarType::String => Ok(Value::Text(text.clone())),
                VarType::Binary => {
                    hex_bytes(text).map(Value::Bytes).ok_or_else(|| format!("\"{text}\" is not hexadecimal bytes ({} is Binary)", var.name))
                }
                VarType::Enumeration => match info.enumeration(var) {
                    Some(e) => match e.value_of(text.trim()) {
                        Some(v) => Ok(Value::Number(v as f64)),
                        None => match text.trim().parse::<i128>() {
                            Ok(i) if cli => check_range(ty, i).map(|_| Value::Number(i as f64)),
                            _ => Err(format!("\"{text}\" is not an item of {} ({})", e.name, e.listing())),
                        },
                    },
                    None => Err(format!("\"{text}\" names nothing: {} has no enumeration type", var.name)),
                },
                VarType::Boolean if cli => match text.trim() {
                    "true" | "1" => Ok(Value::Number(1.0)),
                    "false" | "0" => Ok(Value::Number(0.0)),
                    _ => Err(format!("\"{text}\" is not true or false ({} is Boolean)", var.name)),
                },
                VarType::Boolean => Err(format!("\"{text}\" is not true or false ({} is Boolean)", var.name)),
                VarType::Other => Err(format!("{} parameters are not supported", var.type_name)),
                _ if cli => match text.trim().parse::<i128>() {
                    Ok(i) => parameter_value(var, info, &ParameterValue::Integer(i)),
                    Err(_) => match text.trim().parse::<f64>() {
                        Ok(x) => number(x),
                        Err(_) => Err(format!("\"{text}\" is not a number ({} is {})", var.name, var.type_name)),
                    },
                },
                _ => Err(format!("\"{text}\" is not a number ({} is {})", var.name, var.type_name)),
            }
        }
    }
}

/// `"0a1B"` as bytes [0x0a, 0x1b] (an optional `0x` first).
pub fn hex_bytes(text: &str) -> Option<Vec<u8>> {
    let digits = text.trim().trim_start_matches("0x");
    if !digits.len().is_multiple_of(2) {
        return None;
    }
    (0..digits.len()).step_by(2).map(|i| u8::from_str_radix(digits.get(i..i + 2)?, 16).ok()).collect()
}

/// Set every component's parameter bindings, then the user's overrides (`--set`), in the
/// instantiated state. A binding's error names the SSD line, an override's the `--set`.
pub fn apply_parameters(system: &System, nodes: &mut [Node]) -> Result<(), Error> {
    for (c, node) in system.components.iter().zip(nodes.iter_mut()) {
        let binding = |message: String| Error::System { file: system.file.display().to_string(), line: Some(c.line), message };
        let info = node.instance.info.clone();
        for (name, value) in &c.parameters {
            let v = info.variable(name).ok_or_else(|| {
                binding(format!("component \"{}\": parameter binding names \"{name}\", which {} does not have", c.name, info.model_name))
            })?;
            let value = parameter_value(v, &info, value).map_err(|m| binding(format!("{}.{name}: {m}", c.name)))?;
            set_one(&mut node.instance, v, &value).map_err(|e| binding(format!("setting {}.{name} = {}: {e}", c.name, value.text())))?;
        }
        for (name, value) in &c.overrides {
            let set = |message: String| Error::Settings(format!("parameter {}.{name}: {message}", c.name));
            let v = info.variable(name).ok_or_else(|| set(format!("{} has no variable \"{name}\"", info.model_name)))?;
            let value = parameter_value(v, &info, value).map_err(set)?;
            set_one(&mut node.instance, v, &value).map_err(|e| set(e.to_string()))?;
        }
    }
    Ok(())
}

fn scalar_only(instance: &Instance, var: &VarInfo) -> Result<(), Error> {
    if var.is_array() {
        return Err(Error::Unsupported {
            instance: instance.name.clone(),
            what: format!("{} is an array: set it from a connection", var.name),
        });
    }
    Ok(())
}

/// Set one scalar variable.
pub fn set_one(instance: &mut Instance, var: &VarInfo, value: &Value) -> Result<(), Error> {
    scalar_only(instance, var)?;
    if is_exact(var.ty) {
        instance.set_values(var.ty, &[var.vr], std::slice::from_ref(value))
    } else {
        let x = value
            .number()
            .ok_or_else(|| Error::Unsupported { instance: instance.name.clone(), what: format!("{} takes a number", var.name) })?;
        instance.set_numbers(var.ty, &[var.vr], &[x])
    }
}

/// Get one scalar variable.
pub fn get_one(instance: &mut Instance, var: &VarInfo) -> Result<Value, Error> {
    scalar_only(instance, var)?;
    if is_exact(var.ty) {
        let mut out = [Value::Number(0.0)];
        instance.get_values(var.ty, &[var.vr], &mut out)?;
        let [v] = out;
        Ok(v)
    } else {
        let mut out = [0.0];
        instance.get_numbers(var.ty, &[var.vr], &mut out)?;
        Ok(Value::Number(out[0]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hex_reads_bytes() {
        assert_eq!(hex_bytes("0x0a1B"), Some(vec![0x0a, 0x1b]));
        assert_eq!(hex_bytes(""), Some(vec![]));
        assert_eq!(hex_bytes("abc"), None);
        assert_eq!(hex_bytes("zz"), None);
    }
}
