//! Code emission: exact expressions to straight-line `f64` Rust, and the expansion of
//! `#[derive(NonholonomicModel)]`.
//!
//! Emitted functions evaluate only the variables their outputs use, share every repeated power,
//! monomial and coefficient (hash-consing), and compute what depends on the parameters alone
//! first: each polynomial is grouped by its monomials in the state (q, ν), and the coefficient
//! of each group, a polynomial in the parameters divided by a parameter-only denominator, is
//! one hoisted `let`. That strategy is `omni_core::numeric::program`'s, shared with the run-time
//! tape: the emitter only renders the program's instructions as tokens.

use omni_core::algebra::{Format, Poly, Printer, RatFunc, Sign, SymbolId, SymbolKind, Var};
use omni_core::mechanics::{Equations, ModelSpec};
use omni_core::numeric::program::{Builder, Instr, Name, Op, ProgramError, Slot, Term};
use omni_core::syntax::{parse_and_derive_chain, ParsedModel};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};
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

/// Straight-line code under construction: a [`Builder`]'s program, rendered as `let`s.
pub struct Emitter<'a> {
    b: Bindings<'a>,
    builder: Builder<'a>,
}

fn lit(x: f64) -> TokenStream {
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
        let builder = Builder::new(b.spec);
        Emitter { b, builder }
    }

    fn ident(&self, s: Slot) -> Ident {
        match self.builder.program().names[s.index()] {
            Name::Temp(prefix, k) => format_ident!("{}{}", prefix.letter(), k),
            Name::Output(i) => format_ident!("out{}", i),
        }
    }

    fn term(&self, t: Term) -> TokenStream {
        match t {
            Term::Const(c) => lit(c),
            Term::Slot(x) => {
                let x = self.ident(x);
                quote!(#x)
            }
            Term::Neg(x) => {
                let x = self.ident(x);
                quote!(-#x)
            }
            Term::Scaled(c, x) => {
                let (c, x) = (lit(c), self.ident(x));
                quote!(#c * #x)
            }
            Term::Product(k, x) => {
                let (k, x) = (self.ident(k), self.ident(x));
                quote!(#k * #x)
            }
        }
    }

    fn sum(&self, terms: &[Term]) -> TokenStream {
        if terms.is_empty() {
            return quote!(0.0);
        }
        let parts = terms.iter().map(|&t| self.term(t));
        quote!(#(#parts)+*)
    }

    fn op(&self, op: &Op) -> TokenStream {
        match op {
            // √2 by its name in core (the same correctly rounded value), since its digits as a
            // literal are clippy::approx_constant; no other √n is such a constant.
            Op::Sqrt(2) => quote!(::core::f64::consts::SQRT_2),
            Op::Sqrt(n) => {
                let l = Literal::f64_unsuffixed(f64::from(*n).sqrt());
                quote!(#l)
            }
            Op::Parameter(k) => (self.b.parameter)(*k),
            Op::Coordinate(i) => (self.b.coordinate)(*i),
            Op::Pseudovelocity(a) => (self.b.pseudovelocity)(*a),
            Op::Cos(x) => {
                let x = self.ident(*x);
                quote!(#x.cos())
            }
            Op::Sin(x) => {
                let x = self.ident(*x);
                quote!(#x.sin())
            }
            Op::Mul(x, y) => {
                let (x, y) = (self.ident(*x), self.ident(*y));
                quote!(#x * #y)
            }
            Op::Recip(x) => {
                let x = self.ident(*x);
                quote!(1.0 / #x)
            }
            Op::OneMinusCos { sin, cos } => {
                let (s, c) = (self.ident(*sin), self.ident(*cos));
                quote!(if #c >= 0.0 { #s * #s / (1.0 + #c) } else { 1.0 - #c })
            }
            Op::OnePlusCos { sin, cos } => {
                let (s, c) = (self.ident(*sin), self.ident(*cos));
                quote!(if #c >= 0.0 { 1.0 + #c } else { #s * #s / (1.0 - #c) })
            }
            Op::Sum(terms) => self.sum(terms),
            Op::RecipSum(terms) => {
                let d = self.sum(terms);
                quote!(1.0 / (#d))
            }
            Op::Quotient {
                numer,
                recip,
                grouped,
            } => {
                let (n, r) = (self.sum(numer), self.ident(*recip));
                if *grouped {
                    quote!((#n) * #r)
                } else {
                    quote!(#n * #r)
                }
            }
        }
    }

    fn instr(&self, i: &Instr) -> TokenStream {
        let id = self.ident(i.dest);
        let e = self.op(&i.op);
        quote!(let #id: f64 = #e;)
    }

    /// Emits `let outI: f64 = …;` for the next output and returns its name.
    ///
    /// # Errors
    /// As [`Builder::output`]: an exact constant with no normal `f64`, a limit exceeded.
    fn output(&mut self, r: &RatFunc) -> Result<Ident, ProgramError> {
        let s = self.builder.output(r)?;
        Ok(self.ident(s))
    }

    /// The statements emitted so far: parameter-only first, then state-dependent.
    pub fn statements(&self) -> TokenStream {
        let program = self.builder.program();
        let p = program.parameter.iter().map(|i| self.instr(i));
        let s = program
            .functions
            .iter()
            .flat_map(|f| &f.state)
            .map(|i| self.instr(i));
        quote!(#(#p)* #(#s)*)
    }
}

/// Emits a function body computing the given outputs; `wrap` builds the return value from the
/// output expressions.
///
/// # Errors
/// As [`Builder::output`]: an exact constant with no normal `f64`, a limit exceeded.
pub fn body(
    b: Bindings,
    outputs: &[RatFunc],
    wrap: impl FnOnce(Vec<TokenStream>) -> TokenStream,
) -> Result<TokenStream, ProgramError> {
    let mut em = Emitter::new(b);
    let exprs = outputs
        .iter()
        .map(|r| {
            let id = em.output(r)?;
            Ok(quote!(#id))
        })
        .collect::<Result<Vec<TokenStream>, ProgramError>>()?;
    let stmts = em.statements();
    let ret = wrap(exprs);
    Ok(quote!({ #stmts #ret }))
}

/// The expansion of `#[derive(NonholonomicModel)]`: the impl of the facade trait and the
/// model's callback macro (see [`expand_chain`]), or the compile errors beside a stub impl.
///
/// A variant (`extends(Base)`) cannot see its base's attribute from here: it expands to a call
/// of the base's callback macro, which carries the base's description and passes both to
/// [`expand_chain`] (the facade's `__private::extend!`).
pub fn expand(input: &DeriveInput) -> TokenStream {
    if let Some(base) = omni_core::syntax::extends_of(input) {
        return quote!(#base ! { [#input] });
    }
    expand_chain(std::slice::from_ref(input))
}

/// The expansion for a chain of descriptions, the root first and the model last (a model
/// that extends nothing is a chain of one): the impl for the last struct, and its callback, a
/// hidden `#[macro_export]` macro re-exported beside the struct under the struct's name, so
/// that a path to the struct is a path to the macro in any module or crate. It carries the
/// chain and, called by a variant's derive with the variant's description, calls back
/// `__private::extend!` with the chain extended by it.
pub fn expand_chain(inputs: &[DeriveInput]) -> TokenStream {
    let last = inputs.last().expect("a chain holds at least its model");
    match parse_and_derive_chain(inputs) {
        Ok((parsed, eq)) => match eq.acceleration_omitted() {
            // The generated `acceleration` and `state_derivative` are ν̇ in closed form.
            Some(why) => {
                let message = format!(
                    "{why}, and the generated code evaluates ν̇ in closed form; derive this \
                     model at run time instead (`omni::core::mechanics::derive` on a \
                     `SpecBuilder` spec), whose A, F, first integrals and linearization need no ν̇"
                );
                fallback_in(
                    last,
                    &inputs[0],
                    syn::Error::new(parsed.ident.span(), message),
                )
            }
            None => match emit_impl(inputs, &parsed, &eq) {
                Ok(mut out) => {
                    out.extend(callback(inputs, &parsed));
                    out
                }
                Err(e) => fallback_in(last, &inputs[0], program_error(last, &parsed, &e)),
            },
        },
        Err(e) => fallback_in(last, &inputs[0], e),
    }
}

/// A program that cannot be emitted (an exact constant with no normal `f64`), as a compile
/// error at the model's `#[model]` attribute (at its name when it has none).
fn program_error(input: &DeriveInput, parsed: &ParsedModel, e: &ProgramError) -> syn::Error {
    let message = format!("cannot emit f64 code for this model: {e}");
    match input.attrs.iter().find(|a| a.path().is_ident("model")) {
        Some(attr) => syn::Error::new_spanned(attr, message),
        None => syn::Error::new(parsed.ident.span(), message),
    }
}

/// The model's callback macro; see [`expand_chain`]. Its name is unique in the crate (the
/// `#[macro_export]` namespace is the crate root): the struct's name, then a hash of the
/// chain's source and of the place of the struct's name. The macro carries descriptions as
/// data: a `crate::` path in a variant's `extends(...)` is not the macro's own reference to a
/// crate (clippy's `crate_in_macro_def`), and a model in a function body is allowed one.
fn callback(inputs: &[DeriveInput], parsed: &ParsedModel) -> TokenStream {
    let ident = &parsed.ident;
    let krate = &parsed.krate;
    let at = ident.span().start();
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let key = format!("{}@{}:{}", chain_source(inputs), at.line, at.column);
    for b in key.bytes() {
        hash = (hash ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
    }
    let name = format_ident!("__omni_model_{}_{:016x}", ident, hash);
    quote! {
        #[doc(hidden)]
        #[macro_export]
        #[allow(non_local_definitions, clippy::crate_in_macro_def)]
        macro_rules! #name {
            ($($variant:tt)*) => {
                #krate::__private::extend! { #([#inputs])* $($variant)* }
            };
        }
        #[doc(hidden)]
        #[allow(unused_imports)]
        pub use #name as #ident;
    }
}

/// The source the generated code embeds: each description of the chain, root first.
fn chain_source(inputs: &[DeriveInput]) -> String {
    let parts: Vec<String> = inputs.iter().map(embedded_source).collect();
    parts.join("\n")
}

/// ν̇ in closed form: [`expand_chain`] emits code only for a model that has it.
fn acceleration(eq: &Equations) -> &[RatFunc] {
    eq.acceleration().unwrap_or_default()
}

fn emit_impl(
    inputs: &[DeriveInput],
    parsed: &ParsedModel,
    eq: &Equations,
) -> Result<TokenStream, ProgramError> {
    let spec = eq.spec();
    let ident = &parsed.ident;
    let krate = &parsed.krate;
    let (n, m) = (spec.n(), spec.m());
    let name = &spec.name;
    let source = chain_source(inputs);
    let embedded = omni_core::embedded::write(spec);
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
        .map(|(i, j)| eq.mass_matrix()[(i, j)].clone())
        .collect();
    let mass_body = body(
        bindings(),
        &mass,
        |e| quote!(#na::SMatrix::<f64, #mm, #mm>::from_row_slice(&[#(#e),*])),
    )?;
    let vec_m = |e: Vec<TokenStream>| quote!(#na::SVector::<f64, #mm>::from([#(#e),*]));
    let rhs_body = body(bindings(), eq.rhs(), vec_m)?;
    let acc_body = body(bindings(), acceleration(eq), vec_m)?;
    let qdot: Vec<RatFunc> = (0..n).map(|i| spec.velocity_in_nu(i)).collect();
    let kin_body = body(
        bindings(),
        &qdot,
        |e| quote!(#na::SVector::<f64, #nn>::from([#(#e),*])),
    )?;
    let energy_body = body(
        bindings(),
        std::slice::from_ref(eq.energy()),
        |e| quote!(#(#e)*),
    )?;
    let det = eq.mass_matrix().determinant();
    let printer = Printer::new(&spec.symbols);
    let det_text = printer.print(&det, Format::Ascii);
    let det_body = body(bindings(), std::slice::from_ref(&det), |e| quote!(#(#e)*))?;
    let validate_body = validate_body(eq, bindings(), krate, fields)?;
    let state_body = state_derivative_body(eq, &param, &qdot)?;
    let integral_items = integral_items(eq, &param, fields)?;
    let [config_doc, velocity_doc, mass_doc, parameters_doc] = type_docs(spec, fields);
    let source_doc = source_doc(inputs);
    let values: Vec<TokenStream> = (0..fields.len()).map(param).collect();
    let pcount = Literal::usize_unsuffixed(fields.len());
    let names = |ids: &[SymbolId]| -> Vec<String> {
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
        arg(reads(eq.rhs(), &is_q), "q"),
        arg(reads(eq.rhs(), &is_nu), "nu"),
    );
    let (q_acc, nu_acc) = (
        arg(reads(acceleration(eq), &is_q), "q"),
        arg(reads(acceleration(eq), &is_nu), "nu"),
    );
    let (q_kin, nu_kin) = (
        arg(reads(&qdot, &is_q), "q"),
        arg(reads(&qdot, &is_nu), "nu"),
    );
    let energy = std::slice::from_ref(eq.energy());
    let (q_energy, nu_energy) = (
        arg(reads(energy, &is_q), "q"),
        arg(reads(energy, &is_nu), "nu"),
    );
    Ok(quote! {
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
                    EQUATIONS.get_or_init(|| #krate::__private::equations_from_embedded(#embedded))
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

                #integral_items

                fn validate(&self) -> ::core::result::Result<(), #krate::ParamError> #validate_body
            }
        };
    })
}

/// The body of `state_derivative`: q̇ then ν̇ as one straight-line body over the flat state
/// (so the two share their subexpressions), written into `out`.
fn state_derivative_body(
    eq: &Equations,
    param: &dyn Fn(usize) -> TokenStream,
    qdot: &[RatFunc],
) -> Result<TokenStream, ProgramError> {
    let outputs: Vec<RatFunc> = qdot.iter().chain(acceleration(eq)).cloned().collect();
    flat_body(eq, param, &outputs, "the output (q̇, ν̇) has {} entries")
}

/// A straight-line body over the flat state y = (q, ν) (`state`) writing `outputs` into `out`
/// in order; both lengths asserted, `out`'s with the message `what` (one `{}`: the length).
fn flat_body(
    eq: &Equations,
    param: &dyn Fn(usize) -> TokenStream,
    outputs: &[RatFunc],
    what: &str,
) -> Result<TokenStream, ProgramError> {
    let spec = eq.spec();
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
    let slots = (0..outputs.len()).map(Literal::usize_unsuffixed);
    let inner = body(b, outputs, |e| quote!(#(out[#slots] = #e;)*))?;
    let (len, count) = (
        Literal::usize_unsuffixed(len),
        Literal::usize_unsuffixed(outputs.len()),
    );
    Ok(quote!({
        ::core::assert_eq!(state.len(), #len, "the state (q, ν) has {} entries", #len);
        ::core::assert_eq!(out.len(), #count, #what, #count);
        #inner
    }))
}

/// The trait items for the exact first integrals ([`Equations::first_integrals`]): their
/// count, their values and their gradients over the flat state, and the model from its
/// parameter values (what a simulation needs beside the vector field).
fn integral_items(
    eq: &Equations,
    param: &dyn Fn(usize) -> TokenStream,
    fields: &[Ident],
) -> Result<TokenStream, ProgramError> {
    let integrals: Vec<RatFunc> = eq
        .first_integrals()
        .iter()
        .map(|fi| fi.expr.clone())
        .collect();
    let gradients: Vec<RatFunc> = integrals
        .iter()
        .flat_map(|e| eq.state_gradient(e))
        .collect();
    let values = flat_body(eq, param, &integrals, "the first integrals are {} values")?;
    let grads = flat_body(
        eq,
        param,
        &gradients,
        "the first integrals' gradients are {} values",
    )?;
    let count = Literal::usize_unsuffixed(integrals.len());
    let pcount = Literal::usize_unsuffixed(fields.len());
    let index = (0..fields.len()).map(Literal::usize_unsuffixed);
    Ok(quote! {
        const FIRST_INTEGRALS: usize = #count;

        fn from_parameter_values(values: &[f64]) -> Self {
            ::core::assert_eq!(values.len(), #pcount, "the model has {} parameters", #pcount);
            Self { #(#fields: values[#index]),* }
        }

        #[inline]
        fn first_integrals(&self, state: &[f64], out: &mut [f64]) #values

        #[inline]
        fn first_integral_gradients(&self, state: &[f64], out: &mut [f64]) #grads
    })
}

/// Rustdoc for the generated associated types, which rustdoc would show as nalgebra's
/// expanded `Matrix<f64, Const<n>, …>`: what the entries are, in order.
fn type_docs(spec: &ModelSpec, fields: &[Ident]) -> [String; 4] {
    let shown = |ids: &[SymbolId]| {
        ids.iter()
            .map(|&i| spec.symbols.get(i).unicode.clone())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let symbols: Vec<SymbolId> = spec.parameters.iter().map(|p| p.symbol).collect();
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
fn source_doc(inputs: &[DeriveInput]) -> String {
    let mut text = String::new();
    for (k, input) in inputs.iter().enumerate() {
        if k > 0 {
            text += "\n";
        }
        description_text(input, &mut text);
    }
    // A fence longer than any run of backticks in the text, so no string literal closes it.
    let longest = text.split(|c| c != '`').map(str::len).max().unwrap_or(0);
    let fence = "`".repeat(longest.max(2) + 1);
    let mut doc = String::from(
        " The description the derivation reads (the struct's `#[model]` and `#[param]` \
         attributes, without doc comments). [`equations`](Self::equations) does not read it: it \
         derives the equations from the validated description the compiler embedded.\n\n",
    );
    if inputs.len() > 1 {
        doc += " A variant: its base's description comes first.\n\n";
    }
    doc += &format!(" {fence}text\n");
    for line in text.lines() {
        doc += &format!(" {line}\n");
    }
    doc += &format!(" {fence}\n");
    doc
}

/// One struct and its attributes as text, an entry of `#[model]` and a field a line.
fn description_text(input: &DeriveInput, text: &mut String) {
    let not_doc = |a: &&syn::Attribute| !a.path().is_ident("doc");
    for a in input.attrs.iter().filter(not_doc) {
        match (&a.meta, a.path().is_ident("model")) {
            (syn::Meta::List(list), true) => {
                *text += "#[model(\n";
                for entry in top_level_entries(list.tokens.clone()) {
                    *text += &format!("    {entry},\n");
                }
                *text += ")]\n";
            }
            _ => *text += &format!("{}\n", tokens_text(quote!(#a))),
        }
    }
    *text += &format!("struct {} {{\n", input.ident);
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
            *text += &format!("    {attrs}{name}: {},\n", tokens_text(quote!(#ty)));
        }
    }
    *text += "}\n";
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

/// The model's description as the generated code embeds it (`SOURCE`, for people; `equations()`
/// reads the validated spec instead, in `omni_core::embedded`'s form): the input's tokens without its doc comments, which the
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
    let spec = eq.spec();
    !eq.mass_matrix()
        .to_rows()
        .iter()
        .flatten()
        .any(|r| r.contains_where(|v| !spec.is_parameter_var(v)))
}

/// Rustdoc for the generated impl: the model's variables and parameters in order, with their
/// symbols and sign assumptions, and what `validate` checks.
fn model_doc(eq: &Equations, fields: &[Ident]) -> String {
    let spec = eq.spec();
    let printer = Printer::new(&spec.symbols);
    let show = |i: SymbolId| {
        let s = spec.symbols.get(i);
        if s.unicode == s.name {
            format!("`{}`", s.name)
        } else {
            format!("{} (`{}`)", s.unicode, s.name)
        }
    };
    let list = |ids: &[SymbolId]| ids.iter().map(|&i| show(i)).collect::<Vec<_>>().join(", ");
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
        printer.print(&eq.mass_matrix().determinant(), Format::Unicode),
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
fn validate_body(
    eq: &Equations,
    b: Bindings,
    krate: &syn::Path,
    fields: &[Ident],
) -> Result<TokenStream, ProgramError> {
    let spec = eq.spec();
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
        .mass_matrix()
        .to_rows()
        .into_iter()
        .flatten()
        .chain(eq.rhs().iter().cloned())
        .chain(acceleration(eq).iter().cloned())
        .chain(qdot)
        .chain(std::iter::once(eq.energy().clone()))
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
    let checks_of = |e: Vec<TokenStream>| {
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
    };
    // No divisor: no straight-line code, and no block of its own (`unused_braces`).
    let tail = if outputs.is_empty() {
        checks_of(Vec::new())
    } else {
        body(b, &outputs, checks_of)?
    };
    Ok(quote!({ #(#checks)* #tail }))
}

/// The compile errors, beside a stub impl so that one mistake shows as one error: uses of the
/// model elsewhere still type-check. The derive also uses it for an internal error.
pub fn fallback(input: &DeriveInput, err: syn::Error) -> TokenStream {
    fallback_in(input, input, err)
}

/// [`fallback`] for the last model of a chain, whose dimensions are its root's.
fn fallback_in(input: &DeriveInput, root: &DeriveInput, err: syn::Error) -> TokenStream {
    let errors = err.to_compile_error();
    let is_struct = matches!(input.data, syn::Data::Struct(_)) && input.generics.params.is_empty();
    if !is_struct {
        return errors;
    }
    let ident = &input.ident;
    let krate = omni_core::syntax::crate_path(input);
    let (n, m) = omni_core::syntax::dimensions(root).unwrap_or((1, 1));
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
                const FIRST_INTEGRALS: usize = 0;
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
                fn first_integrals(&self, _: &[f64], _: &mut [f64]) #stub
                fn first_integral_gradients(&self, _: &[f64], _: &mut [f64]) #stub
                fn from_parameter_values(_: &[f64]) -> Self #stub
                fn validate(&self) -> ::core::result::Result<(), #krate::ParamError> #stub
            }
        };
    }
}
