//! Every FMU's own page, made from its model description (which the FMU's variable table
//! generates) and its crate's text: `docs/fmus/<Model>.md` in the documentation site (written by
//! `xtask docs`, compared by `xtask docs --check`) and the same page as
//! `documentation/index.html` inside each archive (FMI 2.0 §2.4.2, FMI 3.0 §2.5.1: importers
//! such as fmpy's GUI show it).
//!
//! The model text is the crate's README.md (the equations, the report's tables and errata it
//! follows), else the `//!` documentation of its `src/lib.rs`; a per-joint-count crate
//! (`fmus/<model>/joints-<n>/`) takes its parent's. The variables, units, enumerations and
//! defaults come only from the description, so the page cannot disagree with the binary.

use anyhow::{Context, Result};
use harness::loading::description::EnumerationType;
use harness::loading::{Causality, ModelInfo, VarInfo};
use std::fmt::Write as _;
use std::path::Path;

/// The model's text from its crate: README.md without its title, or the lib.rs `//!` lines.
pub fn model_text(crate_dir: &Path) -> Result<String> {
    let mut dir = crate_dir;
    loop {
        let readme = dir.join("README.md");
        if readme.exists() {
            let text = std::fs::read_to_string(&readme).with_context(|| format!("reading {}", readme.display()))?;
            // The page has its own title: drop the README's first heading.
            let body = match text.strip_prefix("# ") {
                Some(rest) => rest.split_once('\n').map(|(_, b)| b).unwrap_or(""),
                None => text.as_str(),
            };
            return Ok(body.trim().to_string() + "\n");
        }
        let lib = dir.join("src").join("lib.rs");
        let doc: Vec<String> = match std::fs::read_to_string(&lib) {
            Ok(source) => source
                .lines()
                .take_while(|l| l.starts_with("//!"))
                .map(|l| l.strip_prefix("//! ").or_else(|| l.strip_prefix("//!")).unwrap_or(""))
                .map(str::to_string)
                .collect(),
            Err(_) => Vec::new(),
        };
        let is_joint_crate = dir.file_name().is_some_and(|n| n.to_string_lossy().starts_with("joints-"));
        if !doc.is_empty() && !is_joint_crate {
            // rustdoc's code indentation (two spaces for an equation) becomes a code block.
            return Ok(rustdoc_to_markdown(&doc));
        }
        match dir.parent() {
            Some(parent) if is_joint_crate => dir = parent,
            _ => return Ok(rustdoc_to_markdown(&doc)),
        }
    }
}

/// rustdoc text as Markdown: intra-doc links' brackets dropped, indented lines (the equations)
/// kept as a code block.
fn rustdoc_to_markdown(lines: &[String]) -> String {
    let mut out = String::new();
    let mut in_code = false;
    for line in lines {
        let indented = line.starts_with("  ") && !line.trim().is_empty();
        if indented && !in_code {
            out.push_str("```text\n");
        } else if !indented && in_code {
            out.push_str("```\n");
        }
        in_code = indented;
        if in_code {
            out.push_str(line);
        } else {
            out.push_str(&line.replace("[`", "`").replace("`]", "`"));
        }
        out.push('\n');
    }
    if in_code {
        out.push_str("```\n");
    }
    out.trim().to_string() + "\n"
}

/// A Markdown table cell: no line breaks, pipes escaped.
fn cell(text: &str) -> String {
    text.replace('\n', " ").replace('|', "\\|")
}

fn code(text: &str) -> String {
    if text.is_empty() {
        String::new()
    } else {
        format!("`{}`", text.replace('`', "'"))
    }
}

/// The variable's type as a user reads it: the enumeration's name, else the FMI 3.0 type.
fn type_of(info: &ModelInfo, v: &VarInfo) -> String {
    match info.enumeration(v) {
        Some(e) => format!("[{}](#{})", e.name, anchor(&e.name)),
        None => v.ty.name().to_string(),
    }
}

/// mdBook's heading ids: lower case, spaces to '-', only alphanumerics, '-' and '_' kept.
pub fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// A start value as a user writes it: an enumeration's item by name, with its number.
fn start_of(info: &ModelInfo, v: &VarInfo) -> String {
    let Some(start) = v.start.as_deref() else { return String::new() };
    if let Some(e) = info.enumeration(v) {
        if let Some(name) = start.trim().parse().ok().and_then(|n| e.name_of(n)) {
            return format!("`{name}` ({start})");
        }
    }
    code(start)
}

fn range_of(v: &VarInfo) -> String {
    match (v.min.as_deref(), v.max.as_deref()) {
        (None, None) => String::new(),
        (lo, hi) => format!("[{}, {}]", lo.unwrap_or("−∞"), hi.unwrap_or("∞")),
    }
}

fn enumeration_section(out: &mut String, e: &EnumerationType) {
    let _ = writeln!(out, "### {}\n", e.name);
    if let Some(d) = &e.description {
        let _ = writeln!(out, "{}\n", d.trim());
    }
    out.push_str("| item | value | meaning |\n|---|---|---|\n");
    for (k, (name, value)) in e.items.iter().enumerate() {
        let meaning = e.item_descriptions.get(k).cloned().flatten().unwrap_or_default();
        let _ = writeln!(out, "| `{name}` | {value} | {} |", cell(&meaning));
    }
    out.push('\n');
}

/// A column of a variable table: its heading and how a variable fills it.
type Column<'a> = (&'static str, &'a dyn Fn(&VarInfo) -> String);

/// `### heading`, then a table with a row per variable (nothing when there is none).
fn variable_table(out: &mut String, heading: &str, intro: &str, columns: &[Column], variables: &[&VarInfo]) {
    if variables.is_empty() {
        return;
    }
    let names: Vec<&str> = columns.iter().map(|(h, _)| *h).collect();
    let _ = writeln!(out, "### {heading}\n\n{intro}| {} |\n|{}", names.join(" | "), "---|".repeat(columns.len()));
    for v in variables {
        let cells: Vec<String> = columns.iter().map(|(_, f)| f(v)).collect();
        let _ = writeln!(out, "| {} |", cells.join(" | "));
    }
    out.push('\n');
}

/// The page of one FMU, in Markdown. `info` is one version's description: the docs site shows
/// FMI 3.0's type names, each archive its own version's.
pub fn model_page(info: &ModelInfo, model_text: &str, crate_path: &str) -> String {
    let name = &info.model_name;
    let mut out = String::new();
    let _ = writeln!(out, "# {name}\n");
    let _ = writeln!(out, "{}\n", info.description.as_deref().unwrap_or("").trim());
    let experiment = info
        .default_experiment
        .as_ref()
        .map(|d| {
            format!(
                "{} s to {} s, communication step {} s",
                d.start_time.unwrap_or(0.0),
                d.stop_time.map(|t| t.to_string()).unwrap_or_else(|| "(none)".into()),
                d.step_size.map(|t| t.to_string()).unwrap_or_else(|| "(none)".into())
            )
        })
        .unwrap_or_else(|| "none".into());
    let _ = writeln!(out, "| model identifier | `{}` |\n|---|---|", info.model_identifier);
    let _ = writeln!(out, "| archives | `dist/fmi2/{name}.fmu` (FMI 2.0), `dist/fmi3/{name}.fmu` (FMI 3.0), Co-Simulation |");
    let _ = writeln!(out, "| default experiment | {experiment} |");
    let _ = writeln!(out, "| source | `{crate_path}` |");
    let _ = writeln!(
        out,
        "| capabilities | variable communication step: {}; get/set FMU state: {}; serialize FMU state: {} |",
        info.can_handle_variable_step, info.can_get_and_set_state, info.can_serialize_state
    );
    out.push('\n');
    out.push_str("## The model\n\n");
    out.push_str(model_text.trim());
    out.push_str("\n\n");

    let of = |c: Causality| info.variables.iter().filter(move |v| v.causality == c).collect::<Vec<_>>();
    let inputs = of(Causality::Input);
    let outputs = of(Causality::Output);
    let parameters: Vec<&VarInfo> = info
        .variables
        .iter()
        .filter(|v| matches!(v.causality, Causality::Parameter | Causality::StructuralParameter | Causality::CalculatedParameter))
        .collect();
    let types_note = if info.fmi_major == 2 {
        "Types are FMI 2.0's: Float64 is `Real`, Int32 `Integer`, an enumeration an `Enumeration` of the type named."
    } else {
        "Types are FMI 3.0's; in the FMI 2.0 archive Float64 is `Real`, Int32 `Integer`."
    };
    let _ = writeln!(out, "## Variables\n\n{types_note} Units are SI, as the description declares them.\n");
    let var_name = |v: &VarInfo| format!("`{}`", v.name);
    let ty = |v: &VarInfo| type_of(info, v);
    let unit = |v: &VarInfo| code(v.unit.as_deref().unwrap_or(""));
    let start = |v: &VarInfo| start_of(info, v);
    let description = |v: &VarInfo| cell(v.description.as_deref().unwrap_or(""));
    let variability = |v: &VarInfo| v.variability.as_str().to_string();
    let io: [Column; 5] = [("name", &var_name), ("type", &ty), ("unit", &unit), ("start", &start), ("description", &description)];
    variable_table(&mut out, "Inputs", "", &io, &inputs);
    let output_columns: [Column; 4] = [("name", &var_name), ("type", &ty), ("unit", &unit), ("description", &description)];
    variable_table(&mut out, "Outputs", "", &output_columns, &outputs);
    let mut parameter_columns: Vec<Column> = vec![
        ("name", &var_name),
        ("type", &ty),
        ("unit", &unit),
        ("default", &start),
        ("variability", &variability),
        ("description", &description),
    ];
    // The range column only where the description declares bounds.
    if parameters.iter().any(|v| v.min.is_some() || v.max.is_some()) {
        parameter_columns.insert(4, ("range", &range_of));
    }
    variable_table(
        &mut out,
        "Parameters",
        "A tunable parameter may also change during the run (a scenario event); a fixed one only before initialization. \
         Each Float64 and Int32 parameter declares the range (min, max) within which the model computes finite outputs: \
         a value outside is refused when it is set, with a message naming the parameter and its range; \
         values that cannot go together are refused at initialization, naming them.\n\n",
        &parameter_columns,
        &parameters,
    );
    let used: Vec<&EnumerationType> =
        info.enumerations.iter().filter(|e| info.variables.iter().any(|v| v.declared_type.as_deref() == Some(e.name.as_str()))).collect();
    if !used.is_empty() {
        out.push_str("## Enumerations\n\nSet and read by item name in `harness` (`--set`, scenarios, the event timeline), SSP files and fmpy's GUI; by value where a tool takes only numbers (fmpy's `start_values`).\n\n");
        for e in used {
            enumeration_section(&mut out, e);
        }
    }
    let example = inputs.iter().find(|v| info.enumeration(v).is_none() && v.ty.is_numeric()).map(|v| v.name.as_str());
    let observe: Vec<&str> =
        outputs.iter().filter(|v| v.ty.is_numeric() || info.enumeration(v).is_some()).take(2).map(|v| v.name.as_str()).collect();
    out.push_str("## In fmpy\n\n```python\nfrom fmpy import simulate_fmu\n");
    let _ = write!(out, "result = simulate_fmu('dist/fmi3/{name}.fmu'");
    if let Some(input) = example {
        let _ = write!(out, ", start_values={{'{input}': 0.0}}");
    }
    if !observe.is_empty() {
        let _ = write!(out, ", output={:?}", observe);
    }
    out.push_str(")\n```\n");
    out
}

/// The page as a standalone HTML document (no scripts, no external files).
pub fn html(markdown: &str, title: &str) -> String {
    use pulldown_cmark::{html::push_html, Options, Parser};
    let mut body = String::new();
    push_html(&mut body, Parser::new_ext(markdown, Options::ENABLE_TABLES));
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title>\n<style>\n\
         body {{ font-family: sans-serif; max-width: 60em; margin: 2em auto; line-height: 1.45; }}\n\
         table {{ border-collapse: collapse; }} td, th {{ border: 1px solid #bbb; padding: 0.2em 0.5em; vertical-align: top; }}\n\
         code, pre {{ background: #f3f3f3; }} pre {{ padding: 0.5em; overflow-x: auto; }}\n</style></head>\n<body>\n{body}</body></html>\n",
        harness::studies::crosscheck::html_escape(title)
    )
}
