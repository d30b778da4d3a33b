//! A results table as Parquet: the campaign's CSV text, column by column, with each column's
//! type, unit and meaning in the file's key-value metadata (`harness.schema`, JSON) beside the
//! provenance (`harness.provenance`). The table is built from the CSV text, never from the
//! runs, so a table merged from shards is the same file, byte for byte, as one run in one go.

use crate::output::Output;
use crate::Error;
use parquet::basic::{LogicalType, Repetition, Type as Physical};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::sync::Arc;

/// What a column holds. Every column may be empty (null) but the first, the run number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    Integer,
    Number,
    Text,
}

/// One column of a table: its name (as in the CSV header), kind, unit ("" for none) and meaning.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Column {
    pub name: String,
    pub kind: Kind,
    pub unit: String,
    pub description: String,
}

impl Column {
    pub fn new(name: &str, kind: Kind, unit: &str, description: &str) -> Column {
        Column { name: name.into(), kind, unit: unit.into(), description: description.into() }
    }
}

/// Whether `path` asks for Parquet (its extension), not CSV.
pub fn is_parquet(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("parquet"))
}

enum Values {
    Integer(Vec<i64>),
    Number(Vec<f64>),
    Text(Vec<ByteArray>),
}

/// A Parquet error, named by the file.
fn parquet_error(path: &Path) -> impl Fn(parquet::errors::ParquetError) -> Error + '_ {
    move |e| Error::Data { file: path.display().to_string(), line: None, message: e.to_string() }
}

/// A Parquet file into `output` (named `path` in messages) of `columns` (those from
/// `nullable_from` on may hold nulls), with `harness.schema` and then `metadata` in its footer.
fn open(
    path: &Path,
    output: &mut Output,
    columns: &[Column],
    nullable_from: usize,
    metadata: &[(String, String)],
) -> Result<SerializedFileWriter<std::fs::File>, Error> {
    let fields = columns
        .iter()
        .enumerate()
        .map(|(j, c)| {
            let (physical, logical) = match c.kind {
                Kind::Integer => (Physical::INT64, None),
                Kind::Number => (Physical::DOUBLE, None),
                Kind::Text => (Physical::BYTE_ARRAY, Some(LogicalType::String)),
            };
            let repetition = if j < nullable_from { Repetition::REQUIRED } else { Repetition::OPTIONAL };
            Type::primitive_type_builder(&c.name, physical).with_repetition(repetition).with_logical_type(logical).build().map(Arc::new)
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(parquet_error(path))?;
    let schema = Arc::new(Type::group_type_builder("table").with_fields(fields).build().map_err(parquet_error(path))?);
    let schema_json =
        serde_json::to_string(columns).map_err(|e| Error::Data { file: path.display().to_string(), line: None, message: e.to_string() })?;
    let footer = std::iter::once(("harness.schema".to_string(), schema_json)).chain(metadata.iter().cloned());
    let properties = WriterProperties::builder()
        .set_created_by(format!("harness {}", env!("CARGO_PKG_VERSION")))
        .set_key_value_metadata(Some(footer.map(|(k, v)| KeyValue::new(k, v)).collect()))
        .build();
    SerializedFileWriter::new(output.file()?, schema, Arc::new(properties)).map_err(parquet_error(path))
}

/// One row group: each column's values, with its definition levels where it may hold nulls.
fn write_group(
    writer: &mut SerializedFileWriter<std::fs::File>,
    path: &Path,
    columns: &[Values],
    levels: &[Option<&[i16]>],
) -> Result<(), Error> {
    let mut group = writer.next_row_group().map_err(parquet_error(path))?;
    let mut j = 0;
    while let Some(mut column) = group.next_column().map_err(parquet_error(path))? {
        let def = levels.get(j).copied().flatten();
        match &columns[j] {
            Values::Integer(v) => column.typed::<Int64Type>().write_batch(v, def, None),
            Values::Number(v) => column.typed::<DoubleType>().write_batch(v, def, None),
            Values::Text(v) => column.typed::<ByteArrayType>().write_batch(v, def, None),
        }
        .map_err(parquet_error(path))?;
        column.close().map_err(parquet_error(path))?;
        j += 1;
    }
    group.close().map_err(parquet_error(path))?;
    Ok(())
}

/// Write `table` (CSV with a header naming `columns` in order) to `output` as Parquet, with
/// `metadata` (key, value) in the footer after `harness.schema`; the file gets its name once it
/// is complete.
pub fn write_parquet(mut output: Output, table: &str, columns: &[Column], metadata: &[(String, String)]) -> Result<(), Error> {
    let target = output.target().to_path_buf();
    let path = target.as_path();
    let data = |line: Option<usize>, message: String| Error::Data { file: path.display().to_string(), line, message };
    let mut reader = csv::ReaderBuilder::new().has_headers(true).from_reader(table.as_bytes());
    let header: Vec<String> = reader.headers().map_err(|e| data(Some(1), e.to_string()))?.iter().map(str::to_string).collect();
    let names: Vec<&str> = columns.iter().map(|c| c.name.as_str()).collect();
    if header != names {
        return Err(data(Some(1), format!("the table's columns {header:?} are not the schema's {names:?}")));
    }
    let mut values: Vec<Values> = columns
        .iter()
        .map(|c| match c.kind {
            Kind::Integer => Values::Integer(Vec::new()),
            Kind::Number => Values::Number(Vec::new()),
            Kind::Text => Values::Text(Vec::new()),
        })
        .collect();
    let mut defined: Vec<Vec<i16>> = vec![Vec::new(); columns.len()];
    for (k, record) in reader.records().enumerate() {
        let line = k + 2;
        let record = record.map_err(|e| data(Some(line), e.to_string()))?;
        for (j, field) in record.iter().enumerate() {
            defined[j].push(i16::from(!field.is_empty()));
            if field.is_empty() {
                continue;
            }
            let bad = |e: String| data(Some(line), format!("column {}: {field:?}: {e}", columns[j].name));
            match &mut values[j] {
                Values::Integer(v) => v.push(field.parse().map_err(|e: std::num::ParseIntError| bad(e.to_string()))?),
                Values::Number(v) => v.push(field.parse().map_err(|e: std::num::ParseFloatError| bad(e.to_string()))?),
                Values::Text(v) => v.push(ByteArray::from(field)),
            }
        }
    }
    if defined[0].contains(&0) {
        return Err(data(None, format!("a row without its {}", columns[0].name)));
    }
    let levels: Vec<Option<&[i16]>> = defined.iter().enumerate().map(|(j, d)| (j > 0).then_some(d.as_slice())).collect();
    let mut writer = open(path, &mut output, columns, 1, metadata)?;
    write_group(&mut writer, path, &values, &levels)?;
    writer.close().map_err(parquet_error(path))?;
    output.commit()
}

/// How a trace file lays out the runs' recorded series.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// One row per run and time: run, time, then a column per recorded variable.
    Wide,
    /// One row per run, time and variable: run, time, variable, value (tidy data).
    Long,
}

impl std::str::FromStr for Layout {
    type Err = String;
    fn from_str(text: &str) -> Result<Layout, String> {
        match text {
            "wide" => Ok(Layout::Wide),
            "long" => Ok(Layout::Long),
            _ => Err(format!("\"{text}\" is not wide or long")),
        }
    }
}

/// The runs' recorded series as Parquet, one row group per run, written as the runs finish
/// (the `run` column says which; sort by it for table order). Each variable's unit is in the
/// metadata (`harness.schema`, as for a table).
pub struct TraceWriter {
    writer: SerializedFileWriter<std::fs::File>,
    layout: Layout,
    variables: Vec<String>,
    path: std::path::PathBuf,
    /// Renamed onto `path` when the footer is written.
    output: Output,
}

impl TraceWriter {
    /// A trace file into `output` for the recorded `variables` (name, unit).
    pub fn create(
        mut output: Output,
        layout: Layout,
        variables: &[(String, String)],
        metadata: &[(String, String)],
    ) -> Result<TraceWriter, Error> {
        let column = Column::new;
        let mut columns = vec![
            column("run", Kind::Integer, "", "the run's number in the campaign's table"),
            column("time", Kind::Number, "s", "simulation time"),
        ];
        match layout {
            Layout::Wide => columns.extend(variables.iter().map(|(v, unit)| column(v, Kind::Number, unit, &format!("{v} as recorded")))),
            Layout::Long => {
                let units: Vec<String> = variables.iter().map(|(v, u)| format!("{v} [{u}]")).collect();
                columns.push(column("variable", Kind::Text, "", &format!("the recorded instance.variable: {}", units.join(", "))));
                columns.push(column("value", Kind::Number, "", "its value, in the variable's unit"));
            }
        }
        let path = output.target().to_path_buf();
        let writer = open(&path, &mut output, &columns, columns.len(), metadata)?;
        Ok(TraceWriter { writer, layout, variables: variables.iter().map(|(v, _)| v.clone()).collect(), path, output })
    }

    /// Append run `run`'s record (`rows[k]`: the variables at `time[k]`, in creation order).
    pub fn append(&mut self, run: usize, time: &[f64], rows: &[Vec<f64>]) -> Result<(), Error> {
        let n = self.variables.len();
        let columns: Vec<Values> = match self.layout {
            Layout::Wide => {
                let mut out = vec![Values::Integer(vec![run as i64; time.len()]), Values::Number(time.to_vec())];
                out.extend((0..n).map(|j| Values::Number(rows.iter().map(|r| r[j]).collect())));
                out
            }
            Layout::Long => vec![
                Values::Integer(vec![run as i64; time.len() * n]),
                Values::Number(time.iter().flat_map(|t| std::iter::repeat_n(*t, n)).collect()),
                Values::Text(time.iter().flat_map(|_| self.variables.iter().map(|v| ByteArray::from(v.as_str()))).collect()),
                Values::Number(rows.iter().flat_map(|r| r.iter().copied()).collect()),
            ],
        };
        write_group(&mut self.writer, &self.path, &columns, &[])
    }

    /// Append run `run`'s record: each of the file's variables found by name among `record`'s
    /// columns (NaN where the run did not record it).
    pub fn append_record(&mut self, run: usize, record: &crate::observer::MemoryObserver) -> Result<(), Error> {
        let at: Vec<Option<usize>> = self.variables.iter().map(|v| record.columns.iter().position(|c| c == v)).collect();
        let rows: Vec<Vec<f64>> = record.rows().map(|r| at.iter().map(|k| k.map_or(f64::NAN, |k| r[k])).collect()).collect();
        self.append(run, &record.time, &rows)
    }

    /// Write the footer: the file is complete (one never finished has no footer, and no reader
    /// takes it).
    pub fn finish(mut self) -> Result<(), Error> {
        let path = self.path;
        self.writer.close().map(drop).map_err(parquet_error(&path))?;
        self.output.commit()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_is_written_the_same_every_time_and_bad_fields_are_named() {
        let columns = vec![
            Column::new("run", Kind::Integer, "", "run"),
            Column::new("x", Kind::Number, "s", "a time"),
            Column::new("error", Kind::Text, "", "what went wrong"),
        ];
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.parquet"), dir.path().join("b.parquet"));
        let table = "run,x,error\n0,1.5,\n1,,\"bad, really\"\n";
        let out = |p: &Path| Output::create(p, Default::default()).unwrap();
        write_parquet(out(&a), table, &columns, &[("k".into(), "v".into())]).unwrap();
        write_parquet(out(&b), table, &columns, &[("k".into(), "v".into())]).unwrap();
        let bytes = std::fs::read(&a).unwrap();
        assert_eq!(bytes, std::fs::read(&b).unwrap());
        assert!(bytes.starts_with(b"PAR1") && bytes.ends_with(b"PAR1"));
        let message = write_parquet(out(&a), "run,x,error\n0,fast,\n", &columns, &[]).unwrap_err().to_string();
        assert!(message.contains(":2: column x: \"fast\""), "{message}");
        let message = write_parquet(out(&a), "run,y,error\n", &columns, &[]).unwrap_err().to_string();
        assert!(message.contains("are not the schema's"), "{message}");
    }
}
