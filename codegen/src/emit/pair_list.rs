//! `for_each_pair!`, the compile-time list of every emitted pair: its module, task dimension,
//! arm count, stacked sizes, base kind and arm modules with their joint counts, as literals.
//! Code that needs one item per pair with names or array lengths of its own (the C ABI of
//! `coopdyn-capi`: one `extern "C"` function per pair and arm, `#[repr(C)]` structs of the
//! pair's sizes) invokes it with a `macro_rules!` callback instead of keeping a list of pairs by
//! hand.

use super::ident::{arm_module, snake};
use crate::model::Pair;
use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// The `#[macro_export] macro_rules! for_each_pair` item for `pairs` (in the order given).
pub fn for_each_pair_macro(pairs: &[Pair]) -> TokenStream {
    let entries = pairs.iter().map(|pair| {
        let name = snake(&pair.name);
        let n: Vec<usize> = pair.arms.iter().map(|a| a.joints.len()).collect();
        let m = pair.task_dim();
        let total: usize = n.iter().sum();
        // `load_pair` refuses fewer than two arms, so no underflow.
        let eps = m * (n.len() - 1);
        let lit = Literal::usize_unsuffixed;
        let (ml, nal, jl, nul, el) = (lit(m), lit(n.len()), lit(total), lit(total - eps), lit(eps));
        // `fixed` or `moving` (pair.toml `[base]` of kind free_floating / free_flying): a
        // callback can leave out the pairs whose closed-chain tick does not model their base.
        let base = if pair.base.is_some() {
            quote!(moving)
        } else {
            quote!(fixed)
        };
        let arms = n.iter().enumerate().map(|(i, &d)| {
            let (module, dl) = (arm_module(i), lit(d));
            quote!(#module #dl)
        });
        quote! {
            $callback! {
                pair: #name,
                task_dim: #ml,
                arms: #nal,
                joints: #jl,
                nu: #nul,
                eps: #el,
                base: #base,
                arm: [#(#arms),*]
            }
        }
    });
    quote! {
        /// Calls the macro `$callback` once per pair of this crate, in the order they were
        /// selected: `$callback! { pair: <module>, task_dim: M, arms: NA, joints: Σ N_i,
        /// nu: Σ N_i − M(NA − 1), eps: M(NA − 1), base: fixed | moving, arm: [arm1 N_1, arm2 N_2,
        /// …] }` (literals; `base: moving` for a free-floating or free-flying `[base]`).
        #[macro_export]
        macro_rules! for_each_pair {
            ($callback:ident) => {
                #(#entries)*
            };
        }
    }
}
