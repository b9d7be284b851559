//! How a flag's text is written as the document's value: each setting's [`Grammar`] turns the
//! short command-line form (`--noise 0.05,0.5`) into TOML value text (`{ angle_deg = 0.05,
//! rate_deg_s = 0.5 }`), which the document then reads like the file's own values. The grammar
//! checks only the form (how many parts, numbers where numbers go); what the values mean is
//! checked once, by the converter, for files, flags and Python alike.

use shapeplan_problem::ShapeProfile;

/// The short form of a setting's value on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Grammar {
    /// A number, `0.5`, `-3`, `1e-4`, `inf`, `nan` (checked where it is used).
    Number,
    /// A whole number ≥ 0 (counts, iteration limits).
    Whole,
    /// A seed: a whole number in `0..=18446744073709551615`.
    Seed,
    /// A switch: given means `true`.
    Switch,
    /// A switch that turns a setting off: given means `false` (`--no-write`).
    Negated,
    /// A name (a system, a preset, one of an enum's values), as written.
    Name,
    /// Free text (a path, a grid, `K/N`), as written.
    Text,
    /// Comma-separated numbers, `X` or `X,Y`: a list.
    Numbers,
    /// `NAME=VALUE,…` with numbers: a table (`--contributions body=0.5,left-arm=0.25`).
    Pairs,
    /// `NAME=VALUE`: one entry of a table (`--set m_b=60`); given again with another name, another
    /// entry.
    Assign,
    /// `off` or `ANGLE_DEG,RATE_DEG_S`: sensor noise.
    Noise,
    /// `own`, `off` or `COULOMB,VISCOUS`: friction.
    Friction,
    /// `FX,FY,START,DURATION`: a push.
    Push,
    /// `SHAPE=PROFILE` with the profile's short form (`alpha_ly=pulse:-90:1:2:2:2`): one
    /// constrained shape.
    Constrain,
}

/// A value of the document: TOML value text, and for [`Grammar::Assign`] the entry's name.
#[derive(Clone, Debug, PartialEq)]
pub struct Written {
    /// The name under the setting's key (`m_b` of `--set m_b=60`), if the grammar gives one.
    pub name: Option<String>,
    /// TOML value text.
    pub value: String,
}

impl Grammar {
    /// The form as `--help` shows it (the value's name).
    pub fn value_name(self) -> &'static str {
        match self {
            Grammar::Number => "X",
            Grammar::Whole => "N",
            Grammar::Seed => "SEED",
            Grammar::Switch | Grammar::Negated => "",
            Grammar::Name => "NAME",
            Grammar::Text => "TEXT",
            Grammar::Numbers => "X[,Y]",
            Grammar::Pairs => "NAME=X,..",
            Grammar::Assign => "NAME=X",
            Grammar::Noise => "off|ANGLE_DEG,RATE_DEG_S",
            Grammar::Friction => "own|off|COULOMB,VISCOUS",
            Grammar::Push => "FX,FY,START,DURATION",
            Grammar::Constrain => "SHAPE=PROFILE",
        }
    }

    /// `text` as the document's value; the error says what the form is.
    pub fn write(self, text: &str) -> Result<Written, String> {
        let plain = |value: String| Ok(Written { name: None, value });
        let t = text.trim();
        match self {
            Grammar::Number => plain(float(number(t)?)),
            Grammar::Whole => {
                let n: u64 = t
                    .parse()
                    .map_err(|_| format!("`{t}` is not a whole number >= 0"))?;
                if n > i64::MAX as u64 {
                    return Err(format!("`{t}` is too large (at most {})", i64::MAX));
                }
                plain(n.to_string())
            }
            Grammar::Seed => {
                let n: u64 = t.parse().map_err(|_| {
                    format!(
                        "`{t}` is not a seed (a whole number from 0 to {})",
                        u64::MAX
                    )
                })?;
                plain(seed(n))
            }
            Grammar::Switch => plain("true".into()),
            Grammar::Negated => plain("false".into()),
            Grammar::Name | Grammar::Text => plain(string(t)),
            Grammar::Numbers => {
                let v = numbers(t)?;
                plain(format!(
                    "[{}]",
                    v.into_iter().map(float).collect::<Vec<_>>().join(", ")
                ))
            }
            Grammar::Pairs => {
                let mut seen: Vec<&str> = Vec::new();
                let mut items = Vec::new();
                for part in t.split(',').map(str::trim).filter(|p| !p.is_empty()) {
                    let (k, v) = part
                        .split_once('=')
                        .ok_or_else(|| format!("`{part}` is not of the form NAME=VALUE"))?;
                    let k = k.trim();
                    if seen.contains(&k) {
                        return Err(format!("`{k}` is given more than once"));
                    }
                    seen.push(k);
                    let v = number(v.trim()).map_err(|e| format!("{k}: {e}"))?;
                    items.push(format!("{} = {}", string(k), float(v)));
                }
                if items.is_empty() {
                    return Err("no NAME=VALUE pairs given".into());
                }
                plain(format!("{{ {} }}", items.join(", ")))
            }
            Grammar::Assign => {
                let (k, v) = t
                    .split_once('=')
                    .ok_or_else(|| format!("`{t}` is not of the form NAME=VALUE"))?;
                let k = k.trim();
                if k.is_empty() {
                    return Err(format!("`{t}`: the name is empty"));
                }
                let v = number(v.trim())?;
                Ok(Written {
                    name: Some(k.to_string()),
                    value: float(v),
                })
            }
            // A word (`off`, `own`) is written as a string: the document's reader knows the
            // names (written once, in the schema).
            Grammar::Noise | Grammar::Friction
                if number(t.split(',').next().unwrap_or("")).is_err() =>
            {
                plain(string(t))
            }
            Grammar::Noise => match numbers(t)?[..] {
                [a, r] => plain(format!(
                    "{{ angle_deg = {}, rate_deg_s = {} }}",
                    float(a),
                    float(r)
                )),
                ref v => Err(format!(
                    "expected off or ANGLE_DEG,RATE_DEG_S, got {} values",
                    v.len()
                )),
            },
            Grammar::Friction => match numbers(t)?[..] {
                [c, v] => plain(format!(
                    "{{ coulomb = {}, viscous = {} }}",
                    float(c),
                    float(v)
                )),
                ref v => Err(format!(
                    "expected own, off or COULOMB,VISCOUS, got {} values",
                    v.len()
                )),
            },
            Grammar::Push => match numbers(t)?[..] {
                [fx, fy, start, duration] => plain(format!(
                    "{{ force = [{}, {}], start = {}, duration = {} }}",
                    float(fx),
                    float(fy),
                    float(start),
                    float(duration)
                )),
                ref v => Err(format!(
                    "expected FX,FY,START,DURATION, got {} values",
                    v.len()
                )),
            },
            Grammar::Constrain => {
                let (shape, profile) = t
                    .split_once('=')
                    .ok_or_else(|| format!("`{t}`: expected SHAPE=PROFILE"))?;
                // The profile's one parser (the short form), written as the file writes it.
                let profile = ShapeProfile::parse(profile)?;
                let value = toml::Value::try_from(&profile)
                    .map_err(|e| format!("profile `{profile:?}`: {e}"))?;
                plain(format!(
                    "{{ shape = {}, profile = {} }}",
                    string(shape.trim()),
                    inline(&value)
                ))
            }
        }
    }
}

/// A number as written (Rust's and TOML's spellings of infinity and NaN alike).
fn number(t: &str) -> Result<f64, String> {
    t.parse::<f64>()
        .map_err(|_| format!("`{t}` is not a number"))
}

/// Comma-separated numbers.
fn numbers(t: &str) -> Result<Vec<f64>, String> {
    t.split(',').map(|p| number(p.trim())).collect()
}

/// A float as TOML writes it (the shortest text that reads back to the same bits).
pub(crate) fn float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{v:?}")
    }
}

/// A seed as TOML value text: an integer where TOML's 64-bit signed integers hold it, else a
/// string of its digits (the document reads both).
pub(crate) fn seed(n: u64) -> String {
    if n <= i64::MAX as u64 {
        n.to_string()
    } else {
        string(&n.to_string())
    }
}

/// A TOML basic string.
pub(crate) fn string(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

/// A TOML value as inline value text (tables as `{ … }`).
pub fn inline(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => string(s),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => float(*f),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::Datetime(d) => d.to_string(),
        toml::Value::Array(a) => {
            format!("[{}]", a.iter().map(inline).collect::<Vec<_>>().join(", "))
        }
        toml::Value::Table(t) => {
            if t.is_empty() {
                return "{}".into();
            }
            format!(
                "{{ {} }}",
                t.iter()
                    .map(|(k, v)| format!("{} = {}", string(k), inline(v)))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_form_becomes_toml_value_text() {
        let w = |g: Grammar, t: &str| g.write(t).map(|w| w.value);
        assert_eq!(w(Grammar::Number, "0.1").unwrap(), "0.1");
        assert_eq!(w(Grammar::Number, "2").unwrap(), "2.0");
        assert_eq!(w(Grammar::Number, "-inf").unwrap(), "-inf");
        assert_eq!(w(Grammar::Number, "NaN").unwrap(), "nan");
        assert!(
            w(Grammar::Number, "x")
                .unwrap_err()
                .contains("`x` is not a number")
        );
        assert_eq!(w(Grammar::Whole, "7").unwrap(), "7");
        assert!(w(Grammar::Whole, "-1").is_err());
        assert_eq!(w(Grammar::Seed, "7").unwrap(), "7");
        assert_eq!(
            w(Grammar::Seed, "18446744073709551615").unwrap(),
            "\"18446744073709551615\""
        );
        assert_eq!(w(Grammar::Numbers, "1, 2").unwrap(), "[1.0, 2.0]");
        assert_eq!(
            w(Grammar::Pairs, "body=0.5,left-arm=0.25").unwrap(),
            "{ \"body\" = 0.5, \"left-arm\" = 0.25 }"
        );
        assert!(
            w(Grammar::Pairs, "mass=0.1,mass=0.2")
                .unwrap_err()
                .contains("`mass` is given more than once")
        );
        assert_eq!(
            w(Grammar::Noise, "0.05,0.5").unwrap(),
            "{ angle_deg = 0.05, rate_deg_s = 0.5 }"
        );
        assert_eq!(w(Grammar::Noise, "off").unwrap(), "\"off\"");
        assert_eq!(w(Grammar::Friction, "own").unwrap(), "\"own\"");
        assert_eq!(
            w(Grammar::Push, "0,20,1,0.5").unwrap(),
            "{ force = [0.0, 20.0], start = 1.0, duration = 0.5 }"
        );
        let c = w(Grammar::Constrain, "alpha_ly=hold:5").unwrap();
        assert_eq!(
            c,
            "{ shape = \"alpha_ly\", profile = { \"deg\" = 5.0, \"kind\" = \"hold\" } }"
        );
        let a = Grammar::Assign.write("m_b=60").unwrap();
        assert_eq!((a.name.as_deref(), a.value.as_str()), (Some("m_b"), "60.0"));
        assert_eq!(w(Grammar::Name, "ballbot").unwrap(), "\"ballbot\"");
    }

    #[test]
    fn floats_read_back_to_the_same_bits() {
        for v in [0.1, 1e-300, 2191970546429000260.0, -0.0, 1.0 / 3.0] {
            let text = float(v);
            let back: toml::Value = toml::from_str(&format!("x = {text}")).unwrap();
            assert_eq!(
                back["x"].as_float().unwrap().to_bits(),
                v.to_bits(),
                "{text}"
            );
        }
    }
}
