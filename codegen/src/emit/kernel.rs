//! One generated function from a set of symbolic outputs: signature, doc comment (what, frame,
//! equation, operation count), straight-line body.

use super::body::{Args, body};
use super::ident::ident;
use crate::sym::graph::node;
use crate::sym::{Expr, Input, Node, OpCount};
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
    /// The Rust type: `[f64; n]` or `[[f64; c]; r]`.
    pub fn ty(self) -> TokenStream {
        self.ty_of(&quote!(f64))
    }
    /// `[elem; n]` or `[[elem; c]; r]`.
    fn ty_of(self, elem: &TokenStream) -> TokenStream {
        match self {
            Shape::Vector(n) => {
                let n = Literal::usize_unsuffixed(n);
                quote!([#elem; #n])
            }
            Shape::Matrix(r, c) => {
                let (r, c) = (Literal::usize_unsuffixed(r), Literal::usize_unsuffixed(c));
                quote!([[#elem; #c]; #r])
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

/// How a kernel's signature differs from the default one (every argument a flat `&[f64; n]`,
/// no `#[inline]`).
#[derive(Clone, Copy, Debug, Default)]
pub struct Signature<'a> {
    /// `(slot, rows, columns)` of the arguments passed as matrices `&[[f64; columns]; rows]`
    /// (the argument's length in [`Kernel::args`] is `rows · columns`, read row-major).
    pub matrix_args: &'a [(u16, usize, usize)],
    /// `#[inline]` on the function: small kernels that adapt another kernel's outputs.
    pub inline: bool,
    /// The returned values overwrite the arguments (`&mut`, value `k` into argument `k`; the
    /// shapes must match) instead of being returned: a kernel that transforms a result where it
    /// already lies.
    pub in_place: bool,
    /// `Some(L)`: the lane form, every argument, temporary and result a
    /// `coopdyn_runtime::lanes::Lanes<L>` (L arms of one chain at once, lane by lane the same
    /// operations as the scalar form).
    pub lanes: Option<usize>,
}

/// The emitted function and its operation count.
pub fn emit(k: &Kernel) -> (TokenStream, OpCount) {
    emit_with(k, &Signature::default())
}

/// As [`emit`], with the signature `sig`.
pub fn emit_with(k: &Kernel, sig: &Signature) -> (TokenStream, OpCount) {
    let slots = k.args.iter().map(|a| a.2 as usize + 1).max().unwrap_or(0);
    let mut names: Vec<&str> = vec!["unknown_input"; slots];
    let mut cols = vec![0usize; slots];
    for (name, _, slot) in k.args {
        names[*slot as usize] = name;
    }
    let matrix = |slot: u16| sig.matrix_args.iter().find(|m| m.0 == slot);
    for &(slot, _, c) in sig.matrix_args {
        if let Some(x) = cols.get_mut(slot as usize) {
            *x = c;
        }
    }
    let flat: Vec<Expr> = k
        .returns
        .iter()
        .flat_map(|(_, e)| e.iter().copied())
        .collect();
    let b = body(
        &flat,
        &Args {
            names: &names,
            cols: &cols,
            lanes: sig.lanes,
        },
    );
    let elem = match sig.lanes {
        None => quote!(f64),
        Some(l) => {
            let l = Literal::usize_unsuffixed(l);
            quote!(::coopdyn_runtime::lanes::Lanes<#l>)
        }
    };
    let mut at = 0;
    let mut values = Vec::new();
    let mut types = Vec::new();
    for (shape, exprs) in &k.returns {
        debug_assert_eq!(shape.len(), exprs.len());
        values.push(shape.value(&b.outputs[at..at + shape.len()]));
        types.push(shape.ty_of(&elem));
        at += shape.len();
    }
    let (ret_ty, ret_val) = if sig.in_place {
        debug_assert_eq!(values.len(), k.args.len());
        // Each right-hand side is evaluated in full before its assignment, so an output may
        // read any input entry, including the one it overwrites. A value that is its argument
        // unchanged is not written back.
        let mut writes = TokenStream::new();
        for (((name, _, slot), (_, exprs)), value) in k.args.iter().zip(&k.returns).zip(&values) {
            let unchanged = exprs.iter().enumerate().all(|(i, &e)| {
                let index = i as u16;
                node(e) == Node::Input(Input { slot: *slot, index })
            });
            if !unchanged {
                let target = ident(name);
                writes.extend(quote!(*#target = #value;));
            }
        }
        (quote!(), writes)
    } else if values.len() == 1 {
        let ty = &types[0];
        (quote!(-> #ty), values[0].clone())
    } else {
        (quote!(-> (#(#types),*)), quote!((#(#values),*)))
    };
    let by = if sig.in_place {
        quote!(&mut)
    } else {
        quote!(&)
    };
    let params = k.args.iter().map(|(name, len, slot)| {
        let id = ident(name);
        match matrix(*slot) {
            Some(&(_, r, c)) => {
                debug_assert_eq!(r * c, *len);
                let ty = Shape::Matrix(r, c).ty_of(&elem);
                quote!(#id: #by #ty)
            }
            None => {
                let n = Literal::usize_unsuffixed(*len);
                quote!(#id: #by [#elem; #n])
            }
        }
    });
    let mut doc: Vec<String> = k.doc.clone();
    doc.push(String::new());
    doc.push(format!("Operation count: {}.", b.ops));
    let doc = doc.iter().map(|l| format!(" {l}"));
    let name = ident(k.name);
    let statements = b.statements;
    let inline = if sig.inline {
        quote!(#[inline])
    } else {
        quote!()
    };
    let tokens = quote! {
        #(#[doc = #doc])*
        #inline
        #[allow(unused_variables)]
        pub fn #name(#(#params),*) #ret_ty {
            #statements
            #ret_val
        }
    };
    (tokens, b.ops)
}
