//! Each input field's error, found before computing and worded by the core: the core's own
//! error values (`SchemeError`, `PresetError`, `RequestError`, `ConstantsError`) placed at the
//! field they are about, so every error is shown once, where it is.

use std::collections::BTreeMap;

use subdepth_core::constants::check_k0_for;
use subdepth_core::expr::{Bindings, parse_expr, parse_value};
use subdepth_core::presets::PresetError;
use subdepth_core::request::DepthRequest;
use subdepth_core::request::SchemeSpec;
use subdepth_core::scheme::{Rule, Scheme, SchemeError};

use crate::model::Settings;

/// The errors of the input fields.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FieldErrors {
    /// Per entry of `a0`, its error.
    pub a0: Vec<Option<String>>,
    /// Per entry of `a1`, its error.
    pub a1: Vec<Option<String>>,
    /// Per rule `a2 … a_{m−1}` (arity `m > 2`) and entry, its error.
    pub more: Vec<Vec<Option<String>>>,
    /// Per parameter, its error.
    pub params: BTreeMap<String, String>,
    /// The rules as a whole (eq. 1 lengths, eq. 2 sums), when every entry parses.
    pub rules: Option<String>,
    /// Whether the rules differ in length (the pad button is offered).
    pub unequal: bool,
    /// β (or the polygon β is measured from).
    pub beta: Option<String>,
    /// The ε list.
    pub eps: Option<String>,
    /// K.
    pub k: Option<String>,
}

impl FieldErrors {
    /// Whether any field holds an error.
    pub fn any(&self) -> bool {
        self.entry_errors()
            || !self.params.is_empty()
            || self.rules.is_some()
            || self.beta.is_some()
            || self.eps.is_some()
            || self.k.is_some()
    }

    /// Whether the scheme fields (rules, parameters) hold an error.
    pub fn scheme(&self) -> bool {
        self.entry_errors() || !self.params.is_empty() || self.rules.is_some()
    }

    /// The entries' errors of rule `a_e`.
    pub fn rule(&self, e: usize) -> &[Option<String>] {
        match e {
            0 => &self.a0,
            1 => &self.a1,
            _ => self.more.get(e - 2).map_or(&[], Vec::as_slice),
        }
    }

    /// Whether an entry of any rule does not parse.
    pub fn entry_errors(&self) -> bool {
        self.a0
            .iter()
            .chain(&self.a1)
            .chain(self.more.iter().flatten())
            .any(Option::is_some)
    }

    /// Checks every field of `s` with the core.
    pub fn of(s: &Settings) -> Self {
        let mut out = FieldErrors::default();
        let mut b = Bindings::new();
        for (k, v) in &s.params {
            match parse_value(v) {
                Ok(x) => {
                    b.insert(k.clone(), x);
                }
                Err(source) => {
                    let e = PresetError::BadValue {
                        param: k.clone(),
                        source,
                    };
                    out.params.insert(k.clone(), e.to_string());
                }
            }
        }
        let entries = |rule: Rule, texts: &[String]| -> Vec<Option<String>> {
            texts
                .iter()
                .enumerate()
                .map(|(index, t)| {
                    parse_expr(t, &b).err().map(|source| {
                        SchemeError::Entry {
                            rule,
                            index,
                            source,
                        }
                        .to_string()
                    })
                })
                .collect()
        };
        out.a0 = entries(Rule::Even, &s.a0);
        out.a1 = entries(Rule::Odd, &s.a1);
        out.more = s
            .more_rules
            .iter()
            .enumerate()
            .map(|(e, r)| entries(Rule::of(e + 2), r))
            .collect();
        let rules = s.rules();
        out.unequal = rules.iter().any(|r| r.len() != rules[0].len());
        if !out.entry_errors() && out.params.is_empty() {
            // The preset's own check when the rules are the preset's (its parameters), else
            // the typed rules'.
            let r = match s.active_preset() {
                Some(_) => s
                    .scheme_spec()
                    .resolve()
                    .map(|_| ())
                    .map_err(|e| e.to_string()),
                None if s.arity() == 2 => {
                    Scheme::parse(&s.a0, &s.a1, &b, subdepth_core::Pad::Refuse)
                        .map(|_| ())
                        .map_err(|e| e.to_string())
                }
                None => Scheme::parse_rule_texts(&rules, &b, subdepth_core::Pad::Refuse)
                    .map(|_| ())
                    .map_err(|e| e.to_string()),
            };
            out.rules = r.err();
        }
        out.k = check_k0_for(s.k0, s.arity()).err().map(|e| e.to_string());
        // β and ε: the depth request's own checks, on a trivial scheme so that only these
        // fields are judged.
        let d = s.depth_request(s.mode);
        let trivial = SchemeSpec {
            scheme: Some("chaikin".into()),
            ..Default::default()
        };
        out.beta = DepthRequest {
            scheme: trivial.clone(),
            k0: Some(1),
            ..d.clone()
        }
        .betas()
        .err()
        .map(|e| e.to_string());
        out.eps = DepthRequest {
            scheme: trivial,
            k0: Some(1),
            beta: Some("0".into()),
            betas: None,
            polygon: None,
            ..d
        }
        .start()
        .err()
        .map(|e| e.to_string());
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ternary_errors_name_their_rule() {
        let mut s = Settings::default();
        s.set_arity(3);
        assert!(!FieldErrors::of(&s).any(), "{:?}", FieldErrors::of(&s));
        s.rule_mut(2)[1] = "2/3 + v".into();
        let e = FieldErrors::of(&s);
        assert_eq!(
            e.rule(2)[1].as_deref(),
            Some("a2[1]: unknown name 'v' at column 7")
        );
        s.rule_mut(2)[1] = "1/3".into();
        let e = FieldErrors::of(&s);
        assert!(
            e.rules.as_deref().unwrap().contains("a2 sums to 2/3"),
            "{e:?}"
        );
        s.rule_mut(2)[1] = "2/3".into();
        s.rule_mut(1).push("0".into());
        let e = FieldErrors::of(&s);
        assert!(e.unequal, "{e:?}");
        assert!(e.rules.as_deref().unwrap().contains("a1 has 3"), "{e:?}");
        // K: the ternary cap.
        s.rule_mut(1).pop();
        s.k0 = 14;
        assert!(FieldErrors::of(&s).k.unwrap().contains("arity 3"));
    }

    #[test]
    fn each_error_at_its_field() {
        let mut s = Settings::default();
        assert!(!FieldErrors::of(&s).any(), "{:?}", FieldErrors::of(&s));
        s.beta = "abc".into();
        let e = FieldErrors::of(&s);
        assert!(e.beta.as_deref().unwrap().contains("beta 'abc'"), "{e:?}");
        assert!(e.eps.is_none() && !e.scheme());
        s.beta = "1/10".into();
        s.eps = "1e-3, -2".into();
        let e = FieldErrors::of(&s);
        assert!(e.eps.as_deref().unwrap().contains("-2"), "{e:?}");
        assert!(e.beta.is_none());
        s.eps = "1e-3".into();
        s.a1[1] = "3/4 + v".into();
        let e = FieldErrors::of(&s);
        assert_eq!(
            e.a1[1].as_deref(),
            Some("a1[1]: unknown name 'v' at column 7")
        );
        assert!(e.rules.is_none(), "one error, at the entry");
        s.a1[1] = "1/2".into();
        assert!(
            FieldErrors::of(&s)
                .rules
                .unwrap()
                .contains("a1 sums to 3/4")
        );
        s.a1[1] = "3/4".into();
        s.a0.push("0".into());
        let e = FieldErrors::of(&s);
        assert!(e.unequal && e.rules.unwrap().contains("a0 has 3 entries"));
        s.k0 = 30;
        assert!(FieldErrors::of(&s).k.unwrap().contains("22"));
    }
}
