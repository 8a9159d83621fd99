//! Code emission: exact expressions to straight-line `f64` Rust, and the expansion of
//! `#[derive(NonholonomicModel)]`.
//!
//! Emitted functions evaluate only the variables their outputs use, share every repeated power,
//! monomial and coefficient (hash-consing), and compute what depends on the parameters alone
//! first: each polynomial is grouped by its monomials in the state (q, ν), and the coefficient
//! of each group, a polynomial in the parameters divided by a parameter-only denominator, is
//! one hoisted `let`.

use crate::algebra::{Format, Monomial, Poly, Printer, RatFunc, Role, Sign, SymbolKind, Var, Q};
use crate::mechanics::{Equations, ModelSpec};
use crate::syntax::{parse_and_derive, ParsedModel};
use num_traits::{One, ToPrimitive};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};
use std::collections::HashMap;
use syn::DeriveInput;

/// How the variables of an expression are read in the emitted code.
pub struct Bindings<'a> {
    /// The model.
    pub spec: &'a ModelSpec,
    /// Expression for the k-th parameter value (e.g. `self.lambda`).
    pub parameter: &'a dyn Fn(usize) -> TokenStream,
    /// Expression for coordinate i (e.g. `q[2]`).
    pub coordinate: &'a dyn Fn(usize) -> TokenStream,
    /// Expression for pseudovelocity α (e.g. `nu[0]`).
    pub pseudovelocity: &'a dyn Fn(usize) -> TokenStream,
}

/// Straight-line code under construction.
pub struct Emitter<'a> {
    b: Bindings<'a>,
    params: Vec<TokenStream>,
    state: Vec<TokenStream>,
    cache: HashMap<Key, Ident>,
    next: usize,
}

#[derive(Hash, PartialEq, Eq, Clone)]
enum Key {
    Var(Var),
    Pow(Var, i32),
    Mono(Monomial),
    Coeff(Poly, Poly),
    Recip(Poly),
}

fn lit(c: &Q) -> TokenStream {
    let x = c.to_f64().unwrap_or(f64::NAN);
    let l = Literal::f64_unsuffixed(x.abs());
    if x < 0.0 {
        quote!(-#l)
    } else {
        quote!(#l)
    }
}

impl<'a> Emitter<'a> {
    /// A new emitter with the given bindings.
    pub fn new(b: Bindings<'a>) -> Self {
        Emitter {
            b,
            params: Vec::new(),
            state: Vec::new(),
            cache: HashMap::new(),
            next: 0,
        }
    }

    fn is_param(&self, v: Var) -> bool {
        self.b.spec.is_parameter_var(v)
    }

    fn fresh(&mut self, prefix: &str) -> Ident {
        self.next += 1;
        format_ident!("{}{}", prefix, self.next)
    }

    fn push(&mut self, param: bool, id: &Ident, e: TokenStream) {
        let stmt = quote!(let #id: f64 = #e;);
        if param {
            self.params.push(stmt);
        } else {
            self.state.push(stmt);
        }
    }

    fn var(&mut self, v: Var) -> Ident {
        if let Some(id) = self.cache.get(&Key::Var(v)) {
            return id.clone();
        }
        let spec = self.b.spec;
        let param = self.is_param(v);
        let (id, e) = match v.role {
            Role::Sqrt => {
                // √2 by its name in core (the same correctly rounded value), since its digits
                // as a literal are clippy::approx_constant; no other √n is such a constant.
                let e = if v.index == 2 {
                    quote!(::core::f64::consts::SQRT_2)
                } else {
                    let l = Literal::f64_unsuffixed((v.index as f64).sqrt());
                    quote!(#l)
                };
                (self.fresh("r"), e)
            }
            Role::Real | Role::NonZero => {
                let i = v.index;
                let e = if let Some((_, def)) = spec.combinations.iter().find(|(c, _)| *c == i) {
                    // A named input combination: computed from the field inputs.
                    self.expr(def)
                } else if let Some(k) = spec.parameters.iter().position(|p| p.symbol == i) {
                    (self.b.parameter)(k)
                } else if let Some(k) = spec.coordinates.iter().position(|&c| c == i) {
                    (self.b.coordinate)(k)
                } else if let Some(k) = spec.pseudovelocities.iter().position(|&c| c == i) {
                    (self.b.pseudovelocity)(k)
                } else {
                    panic!(
                        "codegen: variable `{}` has no binding",
                        spec.symbols.get(i).name
                    )
                };
                (self.fresh(if param { "p" } else { "s" }), e)
            }
            Role::Cos | Role::Sin => {
                let plain = spec.symbols.var(v.index);
                let x = self.var(plain);
                let e = if v.role == Role::Cos {
                    quote!(#x.cos())
                } else {
                    quote!(#x.sin())
                };
                (self.fresh(if param { "p" } else { "s" }), e)
            }
        };
        self.push(param, &id, e);
        self.cache.insert(Key::Var(v), id.clone());
        id
    }

    fn pow(&mut self, v: Var, e: i32) -> Ident {
        if e == 1 {
            return self.var(v);
        }
        if let Some(id) = self.cache.get(&Key::Pow(v, e)) {
            return id.clone();
        }
        let param = self.is_param(v);
        let expr = if e < 0 {
            let p = self.pow(v, -e);
            quote!(1.0 / #p)
        } else if e % 2 == 0 {
            let h = self.pow(v, e / 2);
            quote!(#h * #h)
        } else {
            let h = self.pow(v, e - 1);
            let x = self.var(v);
            quote!(#h * #x)
        };
        let id = self.fresh(if param { "p" } else { "s" });
        self.push(param, &id, expr);
        self.cache.insert(Key::Pow(v, e), id.clone());
        id
    }

    /// A product of powers; prefixes are shared.
    fn mono(&mut self, m: &Monomial) -> Option<Ident> {
        let f = m.factors();
        match f.len() {
            0 => None,
            1 => Some(self.pow(f[0].0, f[0].1)),
            _ => {
                if let Some(id) = self.cache.get(&Key::Mono(m.clone())) {
                    return Some(id.clone());
                }
                let head = Monomial::from_factors(f[..f.len() - 1].to_vec());
                let h = self.mono(&head).expect("nonempty");
                let (v, e) = f[f.len() - 1];
                let t = self.pow(v, e);
                let param = f.iter().all(|x| self.is_param(x.0));
                let id = self.fresh(if param { "p" } else { "s" });
                self.push(param, &id, quote!(#h * #t));
                self.cache.insert(Key::Mono(m.clone()), id.clone());
                Some(id)
            }
        }
    }

    /// Σ c·m over the terms of a polynomial, as an expression.
    fn sum(&mut self, p: &Poly) -> TokenStream {
        if p.is_zero() {
            return quote!(0.0);
        }
        let mut parts: Vec<TokenStream> = Vec::new();
        for (m, c) in p.terms() {
            let mono = self.mono(m);
            let t = match (mono, c.is_one(), (-c).is_one()) {
                (None, _, _) => lit(c),
                (Some(id), true, _) => quote!(#id),
                (Some(id), _, true) => quote!(-#id),
                (Some(id), _, _) => {
                    let l = lit(c);
                    quote!(#l * #id)
                }
            };
            parts.push(t);
        }
        quote!(#(#parts)+*)
    }

    /// A hoisted parameter-only value `num / den`.
    fn coefficient(&mut self, num: &Poly, den: &Poly) -> TokenStream {
        if den.is_one() {
            if let Some(c) = num.as_constant() {
                return lit(&c);
            }
            if num.len() == 1 && num.terms()[0].1.is_one() {
                let id = self.mono(&num.terms()[0].0).expect("nonconstant");
                return quote!(#id);
            }
        }
        let key = Key::Coeff(num.clone(), den.clone());
        if let Some(id) = self.cache.get(&key) {
            return quote!(#id);
        }
        let unit = num.as_constant().filter(|c| c.is_one() || (-c).is_one());
        let e = if den.is_one() {
            self.sum(num)
        } else if let Some(c) = unit {
            // ±1/den: no multiplication by ±1 (clippy::neg_multiply).
            let r = self.recip(den);
            if c.is_one() {
                quote!(#r)
            } else {
                quote!(-#r)
            }
        } else {
            let n = self.sum(num);
            let r = self.recip(den);
            if num.len() == 1 {
                quote!(#n * #r)
            } else {
                quote!((#n) * #r)
            }
        };
        let id = self.fresh("k");
        self.push(true, &id, e);
        self.cache.insert(key, id.clone());
        quote!(#id)
    }

    fn recip(&mut self, den: &Poly) -> Ident {
        if let Some(id) = self.cache.get(&Key::Recip(den.clone())) {
            return id.clone();
        }
        let d = self.sum(den);
        let param = den.vars().into_iter().all(|v| self.is_param(v));
        let id = self.fresh(if param { "k" } else { "s" });
        self.push(param, &id, quote!(1.0 / (#d)));
        self.cache.insert(Key::Recip(den.clone()), id.clone());
        id
    }

    /// Emits an expression for a rational function and returns it.
    pub fn expr(&mut self, r: &RatFunc) -> TokenStream {
        if r.is_zero() {
            return quote!(0.0);
        }
        let den = r.denom().clone();
        let den_param = den.vars().into_iter().all(|v| self.is_param(v));
        let (coef_den, state_den) = if den_param {
            (den, None)
        } else {
            (Poly::one(), Some(den))
        };
        // Group the numerator by state monomial.
        let mut groups: Vec<(Monomial, Vec<(Monomial, Q)>)> = Vec::new();
        for (m, c) in r.numer().terms() {
            let (s, p) = m.split(|v| !self.is_param(v));
            match groups.iter_mut().find(|g| g.0 == s) {
                Some(g) => g.1.push((p, c.clone())),
                None => groups.push((s, vec![(p, c.clone())])),
            }
        }
        let mut parts = Vec::new();
        for (s, terms) in groups {
            let coef = Poly::from_terms(terms);
            let unit = coef_den.is_one() && (coef.is_one() || (-&coef).is_one());
            let t = match self.mono(&s) {
                None => self.coefficient(&coef, &coef_den),
                Some(id) if unit && coef.is_one() => quote!(#id),
                Some(id) if unit => quote!(-#id),
                Some(id) => {
                    let k = self.coefficient(&coef, &coef_den);
                    quote!(#k * #id)
                }
            };
            parts.push(t);
        }
        let sum = quote!(#(#parts)+*);
        match state_den {
            None => sum,
            Some(d) => {
                let r = self.recip(&d);
                quote!((#sum) * #r)
            }
        }
    }

    /// The statements emitted so far: parameter-only first, then state-dependent.
    pub fn statements(&self) -> TokenStream {
        let p = &self.params;
        let s = &self.state;
        quote!(#(#p)* #(#s)*)
    }
}

/// Emits a function body computing the given outputs; `wrap` builds the return value from the
/// output expressions.
pub fn body(
    b: Bindings,
    outputs: &[RatFunc],
    wrap: impl FnOnce(Vec<TokenStream>) -> TokenStream,
) -> TokenStream {
    let mut em = Emitter::new(b);
    let exprs: Vec<TokenStream> = outputs
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let e = em.expr(r);
            let id = format_ident!("out{}", i);
            em.state.push(quote!(let #id: f64 = #e;));
            quote!(#id)
        })
        .collect();
    let stmts = em.statements();
    let ret = wrap(exprs);
    quote!({ #stmts #ret })
}

/// The expansion of `#[derive(NonholonomicModel)]`: the impl of the facade trait, or the
/// compile errors beside a stub impl.
pub fn expand(input: &DeriveInput) -> TokenStream {
    match parse_and_derive(input) {
        Ok((parsed, eq)) => emit_impl(input, &parsed, &eq),
        Err(e) => fallback(input, e),
    }
}

fn emit_impl(input: &DeriveInput, parsed: &ParsedModel, eq: &Equations) -> TokenStream {
    let spec = &eq.spec;
    let ident = &parsed.ident;
    let krate = &parsed.krate;
    let (n, m) = (spec.n(), spec.m());
    let name = &spec.name;
    let source = embedded_source(input);
    let fields = &parsed.fields;
    let model_doc = model_doc(eq, fields);
    let param = |k: usize| {
        let f = &fields[k];
        quote!(self.#f)
    };
    let coord = |i: usize| {
        let i = Literal::usize_unsuffixed(i);
        quote!(q[#i])
    };
    let nu = |a: usize| {
        let a = Literal::usize_unsuffixed(a);
        quote!(nu[#a])
    };
    let bindings = || Bindings {
        spec,
        parameter: &param,
        coordinate: &coord,
        pseudovelocity: &nu,
    };
    let na = quote!(#krate::__private::nalgebra);
    let nn = Literal::usize_unsuffixed(n);
    let mm = Literal::usize_unsuffixed(m);
    let mass: Vec<RatFunc> = (0..m)
        .flat_map(|i| (0..m).map(move |j| (i, j)))
        .map(|(i, j)| eq.mass_matrix[(i, j)].clone())
        .collect();
    let mass_body = body(
        bindings(),
        &mass,
        |e| quote!(#na::SMatrix::<f64, #mm, #mm>::from_row_slice(&[#(#e),*])),
    );
    let vec_m = |e: Vec<TokenStream>| quote!(#na::SVector::<f64, #mm>::from([#(#e),*]));
    let rhs_body = body(bindings(), &eq.rhs, vec_m);
    let acc_body = body(bindings(), &eq.acceleration, vec_m);
    let qdot: Vec<RatFunc> = (0..n).map(|i| spec.velocity_in_nu(i)).collect();
    let kin_body = body(
        bindings(),
        &qdot,
        |e| quote!(#na::SVector::<f64, #nn>::from([#(#e),*])),
    );
    let energy_body = body(
        bindings(),
        std::slice::from_ref(&eq.energy),
        |e| quote!(#(#e)*),
    );
    let det = eq.mass_matrix.determinant();
    let printer = Printer::new(&spec.symbols);
    let det_text = printer.print(&det, Format::Ascii);
    let det_body = body(bindings(), std::slice::from_ref(&det), |e| quote!(#(#e)*));
    let validate_body = validate_body(eq, bindings(), krate, fields);
    let state_body = state_derivative_body(eq, &param, &qdot);
    let [config_doc, velocity_doc, mass_doc, parameters_doc] = type_docs(spec, fields);
    let source_doc = source_doc(input);
    let values: Vec<TokenStream> = (0..fields.len()).map(param).collect();
    let pcount = Literal::usize_unsuffixed(fields.len());
    let names = |ids: &[u32]| -> Vec<String> {
        ids.iter()
            .map(|&i| spec.symbols.get(i).name.clone())
            .collect()
    };
    let coordinate_names = names(&spec.coordinates);
    let pseudovelocity_names = names(&spec.pseudovelocities);
    // A parameter the body does not read is named `_q` / `_nu`, so the impl needs no
    // `allow(unused_variables)`.
    let reads =
        |rs: &[RatFunc], what: &dyn Fn(Var) -> bool| rs.iter().any(|r| r.contains_where(what));
    let is_q = |v: Var| spec.is_coordinate_var(v);
    let is_nu = |v: Var| spec.is_pseudovelocity_var(v);
    let arg = |used: bool, name: &str| {
        if used {
            format_ident!("{}", name)
        } else {
            format_ident!("_{}", name)
        }
    };
    let q_mass = arg(reads(&mass, &is_q), "q");
    let q_det = arg(reads(std::slice::from_ref(&det), &is_q), "q");
    let (q_rhs, nu_rhs) = (
        arg(reads(&eq.rhs, &is_q), "q"),
        arg(reads(&eq.rhs, &is_nu), "nu"),
    );
    let (q_acc, nu_acc) = (
        arg(reads(&eq.acceleration, &is_q), "q"),
        arg(reads(&eq.acceleration, &is_nu), "nu"),
    );
    let (q_kin, nu_kin) = (
        arg(reads(&qdot, &is_q), "q"),
        arg(reads(&qdot, &is_nu), "nu"),
    );
    let energy = std::slice::from_ref(&eq.energy);
    let (q_energy, nu_energy) = (
        arg(reads(energy, &is_q), "q"),
        arg(reads(energy, &is_nu), "nu"),
    );
    quote! {
        #[doc(hidden)]
        const _: () = {
            #[automatically_derived]
            // The only lints allowed, both pedantic: straight-line code names its temporaries
            // p1, p11, p101 … (clippy::similar_names), and a function is as long as its
            // formulas (clippy::too_many_lines).
            #[allow(clippy::similar_names, clippy::too_many_lines)]
            #[doc = #model_doc]
            impl #krate::NonholonomicModel for #ident {
                const NAME: &'static str = #name;
                const COORDINATES: usize = #nn;
                const PSEUDOVELOCITIES: usize = #mm;
                const PARAMETERS: usize = #pcount;
                #[doc = #source_doc]
                const SOURCE: &'static str = #krate::__private::source(#source);
                const COORDINATE_NAMES: &'static [&'static str] = &[#(#coordinate_names),*];
                const PSEUDOVELOCITY_NAMES: &'static [&'static str] = &[#(#pseudovelocity_names),*];
                const MASS_DETERMINANT: &'static str = #det_text;
                #[doc = #config_doc]
                type Config = #na::SVector<f64, #nn>;
                #[doc = #velocity_doc]
                type Velocity = #na::SVector<f64, #mm>;
                #[doc = #mass_doc]
                type Mass = #na::SMatrix<f64, #mm, #mm>;
                #[doc = #parameters_doc]
                type Parameters = [f64; #pcount];

                fn config(values: &[f64]) -> Self::Config {
                    ::core::assert_eq!(values.len(), #nn, "a configuration has {} coordinates", #nn);
                    #na::SVector::<f64, #nn>::from_column_slice(values)
                }

                fn velocity(values: &[f64]) -> Self::Velocity {
                    ::core::assert_eq!(values.len(), #mm, "there are {} pseudovelocities", #mm);
                    #na::SVector::<f64, #mm>::from_column_slice(values)
                }

                fn equations() -> &'static #krate::Equations {
                    static EQUATIONS: ::std::sync::OnceLock<#krate::Equations> =
                        ::std::sync::OnceLock::new();
                    EQUATIONS.get_or_init(|| #krate::__private::equations_from_source(Self::SOURCE))
                }

                fn parameter_values(&self) -> Self::Parameters {
                    [#(#values),*]
                }

                #[inline]
                fn mass_matrix(&self, #q_mass: &Self::Config) -> Self::Mass #mass_body

                #[inline]
                fn mass_determinant(&self, #q_det: &Self::Config) -> f64 #det_body

                #[inline]
                fn rhs(&self, #q_rhs: &Self::Config, #nu_rhs: &Self::Velocity) -> Self::Velocity #rhs_body

                #[inline]
                fn acceleration(&self, #q_acc: &Self::Config, #nu_acc: &Self::Velocity) -> Self::Velocity #acc_body

                #[inline]
                fn kinematics(&self, #q_kin: &Self::Config, #nu_kin: &Self::Velocity) -> Self::Config #kin_body

                #[inline]
                fn energy(&self, #q_energy: &Self::Config, #nu_energy: &Self::Velocity) -> f64 #energy_body

                #[inline]
                fn state_derivative(&self, state: &[f64], out: &mut [f64]) #state_body

                fn validate(&self) -> ::core::result::Result<(), #krate::ParamError> #validate_body
            }
        };
    }
}

/// The body of `state_derivative`: q̇ then ν̇ as one straight-line body over the flat state
/// (so the two share their subexpressions), written into `out`.
fn state_derivative_body(
    eq: &Equations,
    param: &dyn Fn(usize) -> TokenStream,
    qdot: &[RatFunc],
) -> TokenStream {
    let spec = &eq.spec;
    let n = spec.n();
    let len = n
        .checked_add(spec.m())
        .expect("n + m is the length of two vectors in memory");
    let at = |k: usize| {
        let k = Literal::usize_unsuffixed(k);
        quote!(state[#k])
    };
    let coordinate = |i: usize| at(i);
    let pseudovelocity = |a: usize| at(n + a);
    let b = Bindings {
        spec,
        parameter: param,
        coordinate: &coordinate,
        pseudovelocity: &pseudovelocity,
    };
    let outputs: Vec<RatFunc> = qdot.iter().chain(&eq.acceleration).cloned().collect();
    let slots = (0..len).map(Literal::usize_unsuffixed);
    let inner = body(b, &outputs, |e| quote!(#(out[#slots] = #e;)*));
    let len = Literal::usize_unsuffixed(len);
    quote!({
        ::core::assert_eq!(state.len(), #len, "the state (q, ν) has {} entries", #len);
        ::core::assert_eq!(out.len(), #len, "the output (q̇, ν̇) has {} entries", #len);
        #inner
    })
}

/// Rustdoc for the generated associated types, which rustdoc would show as nalgebra's
/// expanded `Matrix<f64, Const<n>, …>`: what the entries are, in order.
fn type_docs(spec: &ModelSpec, fields: &[Ident]) -> [String; 4] {
    let shown = |ids: &[u32]| {
        ids.iter()
            .map(|&i| spec.symbols.get(i).unicode.clone())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let symbols: Vec<u32> = spec.parameters.iter().map(|p| p.symbol).collect();
    let names = fields
        .iter()
        .map(|f| format!("`{f}`"))
        .collect::<Vec<_>>()
        .join(", ");
    let (n, m) = (spec.n(), spec.m());
    [
        format!(" q = ({}): `SVector<f64, {n}>`.", shown(&spec.coordinates)),
        format!(
            " ν = ({}) (and ν̇, F): `SVector<f64, {m}>`.",
            shown(&spec.pseudovelocities)
        ),
        format!(" A(q): `SMatrix<f64, {m}, {m}>`."),
        format!(
            " ({}), the fields {names}: `[f64; {}]`.",
            shown(&symbols),
            fields.len()
        ),
    ]
}

/// Rustdoc for the generated `SOURCE`: the description as a code block, an entry of the
/// `#[model]` attribute and a field a line, rather than the one-line token dump rustdoc would
/// show as the constant's value.
fn source_doc(input: &DeriveInput) -> String {
    let not_doc = |a: &&syn::Attribute| !a.path().is_ident("doc");
    let mut text = String::new();
    for a in input.attrs.iter().filter(not_doc) {
        match (&a.meta, a.path().is_ident("model")) {
            (syn::Meta::List(list), true) => {
                text += "#[model(\n";
                for entry in top_level_entries(list.tokens.clone()) {
                    text += &format!("    {entry},\n");
                }
                text += ")]\n";
            }
            _ => text += &format!("{}\n", tokens_text(quote!(#a))),
        }
    }
    text += &format!("struct {} {{\n", input.ident);
    if let syn::Data::Struct(s) = &input.data {
        for f in &s.fields {
            let attrs: Vec<String> = f
                .attrs
                .iter()
                .filter(not_doc)
                .map(|a| tokens_text(quote!(#a)))
                .collect();
            let name = f
                .ident
                .as_ref()
                .map(ToString::to_string)
                .unwrap_or_default();
            let ty = &f.ty;
            let attrs = attrs.iter().map(|a| format!("{a} ")).collect::<String>();
            text += &format!("    {attrs}{name}: {},\n", tokens_text(quote!(#ty)));
        }
    }
    text += "}\n";
    // A fence longer than any run of backticks in the text, so no string literal closes it.
    let longest = text.split(|c| c != '`').map(str::len).max().unwrap_or(0);
    let fence = "`".repeat(longest.max(2) + 1);
    let mut doc = String::from(
        " The description the derivation reads (the struct's `#[model]` and `#[param]` \
         attributes, without doc comments); [`equations`](Self::equations) derives it again at \
         run time.\n\n",
    );
    doc += &format!(" {fence}text\n");
    for line in text.lines() {
        doc += &format!(" {line}\n");
    }
    doc += &format!(" {fence}\n");
    doc
}

/// The comma-separated entries of an attribute's arguments, each as tokens printed.
fn top_level_entries(tokens: TokenStream) -> Vec<String> {
    let mut entries = Vec::new();
    let mut current = TokenStream::new();
    for t in tokens {
        match &t {
            proc_macro2::TokenTree::Punct(p) if p.as_char() == ',' => {
                entries.push(std::mem::take(&mut current));
            }
            _ => current.extend(std::iter::once(t)),
        }
    }
    if !current.is_empty() {
        entries.push(current);
    }
    entries.into_iter().map(tokens_text).collect()
}

/// Tokens as a person writes the description: no space inside brackets, before a comma or
/// around `*`, `/`, `^`, `:`; a call or attribute glued to its arguments; unary minus glued
/// to its operand. Ours rather than the compiler's printer, whose spacing differs between
/// proc-macro and fallback tokens (and between compiler versions).
fn tokens_text(tokens: TokenStream) -> String {
    use proc_macro2::{Delimiter, Spacing, TokenTree};
    let tight = |t: &TokenTree| matches!(t, TokenTree::Punct(p) if "*/^:".contains(p.as_char()));
    let mut out = String::new();
    let mut prev: Option<TokenTree> = None;
    let mut unary = false;
    for t in tokens {
        if let Some(a) = &prev {
            let glued = unary
                || tight(a)
                || tight(&t)
                || matches!(&t, TokenTree::Punct(p) if p.as_char() == ',')
                || matches!(a, TokenTree::Punct(p) if p.as_char() == '#' || p.spacing() == Spacing::Joint)
                || matches!((a, &t), (TokenTree::Ident(_), TokenTree::Group(g))
                    if g.delimiter() != Delimiter::Brace);
            if !glued {
                out.push(' ');
            }
        }
        unary = matches!(&t, TokenTree::Punct(p) if "-+".contains(p.as_char()))
            && matches!(prev, None | Some(TokenTree::Punct(_)));
        match &t {
            TokenTree::Group(g) => {
                let (open, close) = match g.delimiter() {
                    Delimiter::Parenthesis => ("(", ")"),
                    Delimiter::Bracket => ("[", "]"),
                    Delimiter::Brace => ("{ ", " }"),
                    Delimiter::None => ("", ""),
                };
                out += open;
                out += &tokens_text(g.stream());
                out += close;
            }
            other => out += &other.to_string(),
        }
        prev = Some(t);
    }
    out
}

/// The model's description as the generated code embeds it (`SOURCE`, and the run-time
/// derivation of `equations()`): the input's tokens without its doc comments, which the
/// description language does not read and the struct itself keeps.
pub fn embedded_source(input: &DeriveInput) -> String {
    let mut input = input.clone();
    let not_doc = |a: &syn::Attribute| !a.path().is_ident("doc");
    input.attrs.retain(not_doc);
    if let syn::Data::Struct(s) = &mut input.data {
        for f in &mut s.fields {
            f.attrs.retain(not_doc);
        }
    }
    quote!(#input).to_string()
}

/// Whether A is free of the state (parameters and inputs only).
fn mass_is_state_free(eq: &Equations) -> bool {
    let spec = &eq.spec;
    !eq.mass_matrix
        .to_rows()
        .iter()
        .flatten()
        .any(|r| r.contains_where(|v| !spec.is_parameter_var(v)))
}

/// Rustdoc for the generated impl: the model's variables and parameters in order, with their
/// symbols and sign assumptions, and what `validate` checks.
fn model_doc(eq: &Equations, fields: &[Ident]) -> String {
    let spec = &eq.spec;
    let printer = Printer::new(&spec.symbols);
    let show = |i: u32| {
        let s = spec.symbols.get(i);
        if s.unicode == s.name {
            format!("`{}`", s.name)
        } else {
            format!("{} (`{}`)", s.unicode, s.name)
        }
    };
    let list = |ids: &[u32]| ids.iter().map(|&i| show(i)).collect::<Vec<_>>().join(", ");
    let mut doc = format!(
        " The model `{}`, derived by omni: A(q) ν̇ = F(q, ν), q̇ = V(q) ν.\n\n",
        spec.name
    );
    doc += &format!(
        " - coordinates q ({}): {}\n",
        spec.n(),
        list(&spec.coordinates)
    );
    doc += &format!(
        " - pseudovelocities ν ({}): {}\n",
        spec.m(),
        list(&spec.pseudovelocities)
    );
    doc += " - kinematics:";
    for i in 0..spec.n() {
        let q = spec.symbols.get(spec.coordinates[i]);
        let sep = if i == 0 { " " } else { ", " };
        doc += &format!(
            "{sep}d{}/dt = {}",
            q.unicode,
            printer.print(&spec.velocity_in_nu(i), Format::Unicode)
        );
    }
    doc += "\n";
    let state: Vec<String> = spec
        .coordinates
        .iter()
        .chain(&spec.pseudovelocities)
        .map(|&i| spec.symbols.get(i).unicode.clone())
        .collect();
    doc += &format!(
        " - the flat state y of `state_derivative` ({}): ({})\n",
        state.len(),
        state.join(", ")
    );
    doc += &format!(
        " - kinetic energy T = {}\n",
        printer.print(&spec.kinetic_energy, Format::Unicode)
    );
    if !spec.potential_energy.is_zero() {
        doc += &format!(
            " - potential energy U = {}\n",
            printer.print(&spec.potential_energy, Format::Unicode)
        );
    }
    if !spec.dissipation.is_zero() {
        doc += &format!(
            " - Rayleigh function Φ = {}\n",
            printer.print(&spec.dissipation, Format::Unicode)
        );
    }
    if !spec.normalization.is_one() {
        doc += &format!(
            " - the equations are divided by {}\n",
            printer.print(&spec.normalization, Format::Unicode)
        );
    }
    if !spec.time_scale.is_one() {
        doc += &format!(
            " - time τ = s·t with s = {}\n",
            printer.print(&spec.time_scale, Format::Unicode)
        );
    }
    for (c, def) in &spec.combinations {
        doc += &format!(
            " - written in the input combination {} = {}\n",
            show(*c),
            printer.print(def, Format::Unicode)
        );
    }
    doc += "\n Fields, in the order of `parameter_values`:\n\n";
    doc += " | field | symbol | kind |\n |---|---|---|\n";
    for (k, p) in spec.parameters.iter().enumerate() {
        let sym = spec.symbols.get(p.symbol);
        let kind = match (sym.kind, sym.sign) {
            (SymbolKind::Input, _) => "input",
            (_, Sign::Positive) => "parameter, positive",
            (_, Sign::NonZero) => "parameter, nonzero",
            _ => "parameter",
        };
        doc += &format!(" | `{}` | {} | {kind} |\n", fields[k], show(p.symbol));
    }
    let state_free = mass_is_state_free(eq);
    doc += &format!(
        "\n det A = {}; A {}, so {} checks that it is nonsingular.\n",
        printer.print(&eq.mass_matrix.determinant(), Format::Unicode),
        if state_free {
            "does not depend on q"
        } else {
            "depends on q"
        },
        if state_free {
            "`validate`"
        } else {
            "`try_acceleration` (at each q)"
        },
    );
    doc
}

/// The body of `validate`: finiteness and declared signs of the fields in declaration order,
/// then every parameter-only quantity the equations divide by (normalization factor, time
/// scale, denominators of the emitted formulas, in order of first appearance), then, when A is
/// free of q, the singularity test on the exact det A.
fn validate_body(eq: &Equations, b: Bindings, krate: &syn::Path, fields: &[Ident]) -> TokenStream {
    let spec = &eq.spec;
    let printer = Printer::new(&spec.symbols);
    let mut checks = Vec::new();
    for (k, p) in spec.parameters.iter().enumerate() {
        let field = &fields[k];
        let field_name = field.to_string();
        let sym = spec.symbols.get(p.symbol);
        let symbol = &sym.name;
        checks.push(quote! {
            if !self.#field.is_finite() {
                return ::core::result::Result::Err(#krate::ParamError::NotFinite {
                    parameter: #field_name,
                    symbol: #symbol,
                    value: self.#field,
                });
            }
        });
        let (violated, assumption) = match sym.sign {
            Sign::Real => continue,
            Sign::Positive => (quote!(self.#field <= 0.0), quote!(Positive)),
            Sign::NonZero => (quote!(self.#field == 0.0), quote!(NonZero)),
        };
        checks.push(quote! {
            if #violated {
                return ::core::result::Result::Err(#krate::ParamError::Sign {
                    parameter: #field_name,
                    symbol: #symbol,
                    value: self.#field,
                    assumption: #krate::SignAssumption::#assumption,
                });
            }
        });
    }
    // Parameter-only divisors, each once.
    let mut divisors: Vec<(&'static str, RatFunc)> = Vec::new();
    let mut add = |what: &'static str, r: RatFunc| {
        if r.as_constant().is_none() && divisors.iter().all(|(_, d)| *d != r) {
            divisors.push((what, r));
        }
    };
    add("normalization factor", spec.normalization.clone());
    add("time scale", spec.time_scale.clone());
    let is_param_only = |r: &RatFunc| r.vars().into_iter().all(|v| spec.is_parameter_var(v));
    let qdot: Vec<RatFunc> = (0..spec.n()).map(|i| spec.velocity_in_nu(i)).collect();
    let formulas = eq
        .mass_matrix
        .to_rows()
        .into_iter()
        .flatten()
        .chain(eq.rhs.iter().cloned())
        .chain(eq.acceleration.iter().cloned())
        .chain(qdot)
        .chain(std::iter::once(eq.energy.clone()))
        .chain(spec.combinations.iter().map(|(_, d)| d.clone()));
    for r in formulas {
        let d = RatFunc::new(r.denom().clone(), Poly::one());
        if is_param_only(&d) {
            add("denominator", d);
        }
    }
    let state_free_mass = mass_is_state_free(eq);
    let outputs: Vec<RatFunc> = divisors.iter().map(|(_, r)| r.clone()).collect();
    let texts: Vec<String> = outputs
        .iter()
        .map(|r| printer.print(r, Format::Ascii))
        .collect();
    let whats: Vec<&str> = divisors.iter().map(|(w, _)| *w).collect();
    let singular = if state_free_mass {
        let n = Literal::usize_unsuffixed(spec.n());
        quote! {
            // A is free of q: any configuration gives the same matrix.
            let q0 = Self::config(&[0.0; #n]);
            #krate::__private::nonsingular::<Self>(self.mass_determinant(&q0), &self.mass_matrix(&q0))
                .map_err(#krate::ParamError::SingularMassMatrix)?;
        }
    } else {
        quote!()
    };
    let tail = body(b, &outputs, |e| {
        quote! {
            #(
                if !(#e.is_finite() && #e != 0.0) {
                    return ::core::result::Result::Err(#krate::ParamError::Vanishes {
                        quantity: #whats,
                        formula: #texts,
                        value: #e,
                    });
                }
            )*
            #singular
            ::core::result::Result::Ok(())
        }
    });
    quote!({ #(#checks)* #tail })
}

/// The compile errors, beside a stub impl so that one mistake shows as one error: uses of the
/// model elsewhere still type-check. The derive also uses it for an internal error.
pub fn fallback(input: &DeriveInput, err: syn::Error) -> TokenStream {
    let errors = err.to_compile_error();
    let is_struct = matches!(input.data, syn::Data::Struct(_)) && input.generics.params.is_empty();
    if !is_struct {
        return errors;
    }
    let ident = &input.ident;
    let krate = crate::syntax::crate_path(input);
    let (n, m) = crate::syntax::dimensions(input).unwrap_or((1, 1));
    let na = quote!(#krate::__private::nalgebra);
    let nn = Literal::usize_unsuffixed(n);
    let mm = Literal::usize_unsuffixed(m);
    let stub = quote!({ ::core::panic!("this model did not compile") });
    quote! {
        #errors
        const _: () = {
            #[automatically_derived]
            impl #krate::NonholonomicModel for #ident {
                const NAME: &'static str = "";
                const COORDINATES: usize = #nn;
                const PSEUDOVELOCITIES: usize = #mm;
                const PARAMETERS: usize = 0;
                const SOURCE: &'static str = "";
                const COORDINATE_NAMES: &'static [&'static str] = &[];
                const PSEUDOVELOCITY_NAMES: &'static [&'static str] = &[];
                const MASS_DETERMINANT: &'static str = "";
                type Config = #na::SVector<f64, #nn>;
                type Velocity = #na::SVector<f64, #mm>;
                type Mass = #na::SMatrix<f64, #mm, #mm>;
                type Parameters = [f64; 0];
                fn config(_: &[f64]) -> Self::Config #stub
                fn velocity(_: &[f64]) -> Self::Velocity #stub
                fn equations() -> &'static #krate::Equations #stub
                fn parameter_values(&self) -> Self::Parameters #stub
                fn mass_matrix(&self, _: &Self::Config) -> Self::Mass #stub
                fn mass_determinant(&self, _: &Self::Config) -> f64 #stub
                fn rhs(&self, _: &Self::Config, _: &Self::Velocity) -> Self::Velocity #stub
                fn acceleration(&self, _: &Self::Config, _: &Self::Velocity) -> Self::Velocity #stub
                fn kinematics(&self, _: &Self::Config, _: &Self::Velocity) -> Self::Config #stub
                fn energy(&self, _: &Self::Config, _: &Self::Velocity) -> f64 #stub
                fn state_derivative(&self, _: &[f64], _: &mut [f64]) #stub
                fn validate(&self) -> ::core::result::Result<(), #krate::ParamError> #stub
            }
        };
    }
}
