//! Values across the boundary: Python dicts into TOML (so a dict goes down the scenario
//! file's path and its errors are the file's), JSON documents into Python objects (so
//! `to_dict()` is exactly what the CLI's `--json` prints), matrices into numpy arrays.

use crate::error::Failure;
use nalgebra::DMatrix;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// Deepest nesting a dict may have (the schema's is 4: `trajectory.segments[i].points[j]`);
/// checked so that a self-referencing dict is an error, not a stack overflow.
const MAX_DEPTH: usize = 16;

/// A Python value of the scenario schema as TOML: dicts (string keys), lists and tuples (and
/// anything with `tolist()`, such as numpy arrays), strings, bools, ints and floats. `path`
/// names the value in errors (`trajectory.to[1]`).
pub fn to_toml(value: &Bound<'_, PyAny>, path: &str, depth: usize) -> Result<toml::Value, Failure> {
    let field = || {
        if path.is_empty() {
            "(dict)".to_string()
        } else {
            path.to_string()
        }
    };
    if depth > MAX_DEPTH {
        return Err(Failure::at(
            field(),
            format!("nested deeper than {MAX_DEPTH} levels"),
        ));
    }
    // bool before int: Python's bool is an int.
    if let Ok(b) = value.cast::<PyBool>() {
        return Ok(toml::Value::Boolean(b.is_true()));
    }
    if value.is_instance_of::<PyInt>() {
        return match (value.extract::<i64>(), value.extract::<u64>()) {
            (Ok(i), _) => Ok(toml::Value::Integer(i)),
            // Beyond TOML's integers but a u64 (a seed): the digits, as a file writes it.
            (_, Ok(u)) => Ok(toml::Value::String(u.to_string())),
            _ => Err(Failure::at(field(), "integer out of range (64-bit)")),
        };
    }
    if value.is_instance_of::<PyFloat>() {
        let x: f64 = value
            .extract()
            .map_err(|_| Failure::at(field(), "not a float"))?;
        return Ok(toml::Value::Float(x));
    }
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(toml::Value::String(s.to_string()));
    }
    if let Ok(d) = value.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in d.iter() {
            let key: String = k.extract().map_err(|_| {
                Failure::at(
                    field(),
                    format!("keys must be strings, got {}", type_name(&k)),
                )
            })?;
            // A None value is a key left out (the default applies).
            if v.is_none() {
                continue;
            }
            let sub = if path.is_empty() {
                key.clone()
            } else {
                format!("{path}.{key}")
            };
            table.insert(key, to_toml(&v, &sub, depth + 1)?);
        }
        return Ok(toml::Value::Table(table));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        if let Ok(n) = value.len()
            && n > MAX_NUMBERS
        {
            return Err(Failure::at(
                field(),
                format!("{n} values, more than any key takes (at most {MAX_NUMBERS})"),
            ));
        }
        let mut out = Vec::new();
        for (i, v) in value
            .try_iter()
            .map_err(|_| Failure::at(field(), "not iterable"))?
            .enumerate()
        {
            let v = v.map_err(|_| Failure::at(field(), "not iterable"))?;
            out.push(to_toml(&v, &format!("{}[{i}]", field()), depth + 1)?);
        }
        return Ok(toml::Value::Array(out));
    }
    // numpy arrays and scalars: their plain Python form (the length checked first).
    if let Ok(n) = value.len()
        && n > MAX_NUMBERS
    {
        return Err(Failure::at(
            field(),
            format!("{n} values, more than any key takes (at most {MAX_NUMBERS})"),
        ));
    }
    if let Ok(plain) = value.call_method0("tolist")
        && !plain.is(value)
    {
        return to_toml(&plain, path, depth + 1);
    }
    if let Ok(x) = value.call_method0("__float__") {
        return to_toml(&x, path, depth + 1);
    }
    Err(Failure::at(
        field(),
        format!(
            "{} is not a value of the scenario schema (dict, list, str, bool, int, float)",
            type_name(value)
        ),
    ))
}

fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type()
        .name()
        .map_or_else(|_| "?".to_string(), |n| n.to_string())
}

/// A JSON document as Python objects (dicts, lists, floats, ints, strings, None), through
/// Python's own `json` module so the numbers are parsed exactly as `json.loads` of the
/// CLI's output parses them.
pub fn json_to_py<'py>(
    py: Python<'py>,
    doc: &impl serde::Serialize,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(doc)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// A matrix as a 2-D float64 numpy array of the same shape.
pub fn matrix<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// A slice as a 1-D float64 numpy array.
pub fn vector<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// The longest sequence of numbers an argument may be (shape vectors have at most a few
/// entries; the cap bounds the conversion's time and memory before the length is checked).
pub const MAX_NUMBERS: usize = 100_000;

/// A sequence of numbers from Python (list, tuple, numpy array), `field` named when it is
/// not one.
pub fn numbers(field: &str, value: &Bound<'_, PyAny>) -> Result<Vec<f64>, Failure> {
    // The length first, before anything is converted (a 5·10⁷-element array took 3.4 s and
    // 2.3 GB before the shape check refused it).
    if let Ok(n) = value.len()
        && n > MAX_NUMBERS
    {
        return Err(Failure::at(
            field,
            format!("{n} values, more than any argument takes (at most {MAX_NUMBERS})"),
        ));
    }
    let plain = match value.call_method0("tolist") {
        Ok(p) => p,
        Err(_) => value.clone(),
    };
    plain.extract::<Vec<f64>>().map_err(|_| {
        Failure::at(
            field,
            format!("expected a sequence of numbers, got {}", type_name(value)),
        )
    })
}

/// The `{name: number}` pairs of a dict (parameter overrides, contribution ratios), in order;
/// errors name `table` or `table.name`.
pub fn named_numbers(d: &Bound<'_, PyDict>, table: &str) -> Result<Vec<(String, f64)>, Failure> {
    d.iter()
        .map(|(k, v)| {
            let name: String = k
                .extract()
                .map_err(|_| Failure::at(table, "names must be strings"))?;
            let x: f64 = v
                .extract()
                .map_err(|_| Failure::at(format!("{table}.{name}"), "must be a number"))?;
            Ok((name, x))
        })
        .collect()
}
