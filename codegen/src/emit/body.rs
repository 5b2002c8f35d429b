//! Straight-line kernel bodies: a scheduled `sym::Program` as Rust statements.

use super::ident::{ident, temp};
use crate::sym::schedule::{Operand, Program, Step};
use crate::sym::{Expr, OpCount, schedule};
use proc_macro2::{Literal, TokenStream};
use quote::quote;
use std::collections::HashSet;

/// An f64 literal (shortest round-trip form), negative numbers as `-lit`.
pub fn literal(x: f64) -> TokenStream {
    let text = format!("{:?}", x.abs());
    let text = if text.contains('.') || text.contains('e') {
        text
    } else {
        format!("{text}.0")
    };
    let lit: Literal = text
        .parse()
        .unwrap_or_else(|_| Literal::f64_unsuffixed(x.abs()));
    if x.is_sign_negative() && x != 0.0 {
        quote!(-#lit)
    } else {
        quote!(#lit)
    }
}

/// Names the kernel arguments: slot `k` of `sym::Input` is the array `names[k]`, read as
/// `name[i]`, or as `name[i / c][i % c]` when `cols[k] = c > 0` (a matrix argument, row-major).
pub struct Args<'a> {
    pub names: &'a [&'a str],
    /// Columns of each slot's matrix argument; `0` (or no entry) for a flat array.
    pub cols: &'a [usize],
    /// `Some(L)`: every argument and temporary is a `coopdyn_runtime::lanes::Lanes<L>` (a lane
    /// kernel): constant outputs are splat, `√` and `sincos` are the lanes' own.
    pub lanes: Option<usize>,
}

impl Args<'_> {
    fn operand(&self, o: Operand) -> TokenStream {
        match o {
            Operand::Temp(t) => {
                let id = temp(t);
                quote!(#id)
            }
            Operand::Const(x) => literal(x),
            Operand::Input(i) => {
                let name = ident(
                    self.names
                        .get(i.slot as usize)
                        .copied()
                        .unwrap_or("unknown_input"),
                );
                let index = i.index as usize;
                match self.cols.get(i.slot as usize).copied().unwrap_or(0) {
                    0 => {
                        let idx = Literal::usize_unsuffixed(index);
                        quote!(#name[#idx])
                    }
                    c => {
                        let (r, c) = (
                            Literal::usize_unsuffixed(index / c),
                            Literal::usize_unsuffixed(index % c),
                        );
                        quote!(#name[#r][#c])
                    }
                }
            }
        }
    }
}

/// A scheduled kernel: the statements computing every temporary, and the output operands.
pub struct Body {
    pub statements: TokenStream,
    pub outputs: Vec<TokenStream>,
    pub ops: OpCount,
}

/// Schedules `outputs` and writes the statements; each output becomes an operand expression.
pub fn body(outputs: &[Expr], args: &Args) -> Body {
    let prog: Program = schedule(outputs);
    let mut used = HashSet::new();
    let mut mark = |o: &Operand| {
        if let Operand::Temp(t) = o {
            used.insert(*t);
        }
    };
    for (_, step) in &prog.steps {
        match step {
            Step::Add(a, b) | Step::Sub(a, b) | Step::Mul(a, b) | Step::Div(a, b) => {
                mark(a);
                mark(b);
            }
            Step::Neg(a) | Step::Sqrt(a) | Step::SinCos(a) => mark(a),
        }
    }
    prog.outputs.iter().for_each(&mut mark);
    let mut statements = TokenStream::new();
    for (t, step) in &prog.steps {
        let id = temp(*t);
        let s = match *step {
            Step::Add(a, b) => {
                let (a, b) = (args.operand(a), args.operand(b));
                quote!(let #id = #a + #b;)
            }
            Step::Sub(a, b) => {
                let (a, b) = (args.operand(a), args.operand(b));
                quote!(let #id = #a - #b;)
            }
            Step::Mul(a, b) => {
                let (a, b) = (args.operand(a), args.operand(b));
                quote!(let #id = #a * #b;)
            }
            Step::Div(a, b) => {
                let (a, b) = (args.operand(a), args.operand(b));
                quote!(let #id = #a / #b;)
            }
            Step::Neg(a) => {
                let a = args.operand(a);
                quote!(let #id = -#a;)
            }
            Step::Sqrt(a) => {
                let a = args.operand(a);
                match args.lanes {
                    None => quote!(let #id = ::libm::sqrt(#a);),
                    Some(_) => quote!(let #id = #a.sqrt();),
                }
            }
            Step::SinCos(a) => {
                let a = args.operand(a);
                let cid = temp(t + 1);
                let used = (used.contains(t), used.contains(&(t + 1)));
                match (args.lanes, used) {
                    (_, (false, false)) => quote!(),
                    (None, (true, true)) => quote!(let (#id, #cid) = ::libm::sincos(#a);),
                    (None, (true, false)) => quote!(let #id = ::libm::sin(#a);),
                    (None, (false, true)) => quote!(let #cid = ::libm::cos(#a);),
                    (Some(_), (true, true)) => quote!(let (#id, #cid) = #a.sincos();),
                    (Some(_), (true, false)) => quote!(let #id = #a.sin();),
                    (Some(_), (false, true)) => quote!(let #cid = #a.cos();),
                }
            }
        };
        statements.extend(s);
    }
    let outputs = prog
        .outputs
        .iter()
        .map(|&o| match (o, args.lanes) {
            (Operand::Const(x), Some(l)) => {
                let (x, l) = (literal(x), Literal::usize_unsuffixed(l));
                quote!(::coopdyn_runtime::lanes::Lanes::<#l>::splat(#x))
            }
            _ => args.operand(o),
        })
        .collect();
    Body {
        statements,
        outputs,
        ops: prog.ops,
    }
}
