//! One generated function from a set of symbolic outputs: signature, doc comment (what, frame,
//! equation, operation count), straight-line body.

use super::body::{Args, body};
use super::ident::ident;
use crate::sym::{Expr, OpCount};
use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// Shape of one returned value.
#[derive(Clone, Copy, Debug)]
pub enum Shape {
    Vector(usize),
    Matrix(usize, usize),
}

impl Shape {
    fn len(self) -> usize {
        match self {
            Shape::Vector(n) => n,
            Shape::Matrix(r, c) => r * c,
        }
    }
    fn ty(self) -> TokenStream {
        match self {
            Shape::Vector(n) => {
                let n = Literal::usize_unsuffixed(n);
                quote!([f64; #n])
            }
            Shape::Matrix(r, c) => {
                let (r, c) = (Literal::usize_unsuffixed(r), Literal::usize_unsuffixed(c));
                quote!([[f64; #c]; #r])
            }
        }
    }
    fn value(self, items: &[TokenStream]) -> TokenStream {
        match self {
            Shape::Vector(_) => quote!([#(#items),*]),
            Shape::Matrix(_, c) => {
                let rows = items.chunks(c).map(|row| quote!([#(#row),*]));
                quote!([#(#rows),*])
            }
        }
    }
}

/// A kernel to emit.
pub struct Kernel<'a> {
    pub name: &'static str,
    /// Doc lines: what it computes, frame, dimensions, SPEC.md equation. The op count is appended.
    pub doc: Vec<String>,
    /// `(argument name, length, slot)`: the parameters, in order; `sym::Input { slot, .. }`
    /// reads the argument with that slot.
    pub args: &'a [(&'a str, usize, u16)],
    /// Returned values (one, or a tuple), each with the row-major flattened expressions.
    pub returns: Vec<(Shape, Vec<Expr>)>,
}

/// The emitted function and its operation count.
pub fn emit(k: &Kernel) -> (TokenStream, OpCount) {
    let slots = k.args.iter().map(|a| a.2 as usize + 1).max().unwrap_or(0);
    let mut names: Vec<&str> = vec!["unknown_input"; slots];
    for (name, _, slot) in k.args {
        names[*slot as usize] = name;
    }
    let flat: Vec<Expr> = k
        .returns
        .iter()
        .flat_map(|(_, e)| e.iter().copied())
        .collect();
    let b = body(&flat, &Args { names: &names });
    let mut at = 0;
    let mut values = Vec::new();
    let mut types = Vec::new();
    for (shape, exprs) in &k.returns {
        debug_assert_eq!(shape.len(), exprs.len());
        values.push(shape.value(&b.outputs[at..at + shape.len()]));
        types.push(shape.ty());
        at += shape.len();
    }
    let (ret_ty, ret_val) = if values.len() == 1 {
        (types[0].clone(), values[0].clone())
    } else {
        (quote!((#(#types),*)), quote!((#(#values),*)))
    };
    let params = k.args.iter().map(|(name, len, _)| {
        let id = ident(name);
        let n = Literal::usize_unsuffixed(*len);
        quote!(#id: &[f64; #n])
    });
    let mut doc: Vec<String> = k.doc.clone();
    doc.push(String::new());
    doc.push(format!("Operation count: {}.", b.ops));
    let doc = doc.iter().map(|l| format!(" {l}"));
    let name = ident(k.name);
    let statements = b.statements;
    let tokens = quote! {
        #(#[doc = #doc])*
        #[allow(unused_variables)]
        pub fn #name(#(#params),*) -> #ret_ty {
            #statements
            #ret_val
        }
    };
    (tokens, b.ops)
}
