//! Every Rust name the generator writes is made here (as prost keeps its sanitising in one
//! `ident.rs`): URDF and pair names may contain `-`, `.`, leading digits or keywords.

use proc_macro2::{Ident, Span};

/// A `snake_case` identifier from arbitrary text: non-alphanumerics become `_`, a leading digit
/// gets a `_` prefix, keywords become raw identifiers' safe form `name_`.
pub fn snake(s: &str) -> Ident {
    let mut out: String = s
        .chars()
        .map(|ch| {
            if ch.is_ascii_alphanumeric() {
                ch.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, '_');
    }
    if syn::parse_str::<syn::Ident>(&out).is_err()
        || out == "self"
        || out == "crate"
        || out == "super"
    {
        out.push('_');
    }
    Ident::new(&out, Span::call_site())
}

/// A `CamelCase` type name from `snake_case`-ish text.
pub fn camel(s: &str) -> Ident {
    let mut out = String::new();
    let mut up = true;
    for ch in s.chars() {
        if ch.is_ascii_alphanumeric() {
            if up {
                out.push(ch.to_ascii_uppercase());
            } else {
                out.push(ch);
            }
            up = false;
        } else {
            up = true;
        }
    }
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, 'P');
    }
    Ident::new(&out, Span::call_site())
}

/// The module of arm `i` (0-based) of a pair.
pub fn arm_module(i: usize) -> Ident {
    Ident::new(&format!("arm{}", i + 1), Span::call_site())
}

/// The module of distinct chain `i` (0-based, in order of first use) of a pair.
pub fn chain_module(i: usize) -> Ident {
    Ident::new(&format!("chain{}", i + 1), Span::call_site())
}

/// Temporary number `k` of a kernel body.
pub fn temp(k: usize) -> Ident {
    Ident::new(&format!("t{k}"), Span::call_site())
}

/// Any fixed name.
pub fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}
