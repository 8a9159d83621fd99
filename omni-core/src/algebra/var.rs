//! Variables of the polynomial ring and the table that names them.

use std::collections::BTreeMap;

/// What a variable stands for inside a monomial; it decides the reduction rules that keep
/// products in normal form, so the rules need no table lookup.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub enum Role {
    /// A real symbol that may vanish: exponents are never negative.
    Real,
    /// A symbol declared nonzero (or positive): negative exponents are allowed (Λ⁻¹).
    NonZero,
    /// `cos q` of the coordinate whose symbol index is the variable's index.
    Cos,
    /// `sin q` of the coordinate whose symbol index is the variable's index;
    /// its exponent is kept at 0 or 1 by sin² = 1 − cos².
    Sin,
    /// `√n`, where `n` (squarefree, ≥ 2) is the variable's index; exponent 0 or 1 by (√n)² = n.
    Sqrt,
}

/// A variable: a symbol of a [`Symbols`] table, or a trigonometric or algebraic atom.
///
/// Invariant: for `Real`/`NonZero`/`Cos`/`Sin` the index is the raw number of a [`SymbolId`];
/// for `Sqrt` it is the radicand, a prime (√6 is the product √2·√3, so each value has one
/// form). The derived order (index, then role) is the canonical variable order. The fields are
/// private so that a radicand is never read as a symbol: [`Var::symbol`] and [`Var::radicand`]
/// tell them apart.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub struct Var {
    index: u32,
    role: Role,
}

impl Var {
    /// The real variable of a symbol (exponents never negative).
    pub fn real(s: SymbolId) -> Var {
        Var::from_parts(s.0, Role::Real)
    }

    /// The variable of a symbol declared nonzero (negative exponents allowed).
    pub fn nonzero(s: SymbolId) -> Var {
        Var::from_parts(s.0, Role::NonZero)
    }

    /// The atom `cos q` of a coordinate's symbol.
    pub fn cos(s: SymbolId) -> Var {
        Var::from_parts(s.0, Role::Cos)
    }

    /// The atom `sin q` of a coordinate's symbol.
    pub fn sin(s: SymbolId) -> Var {
        Var::from_parts(s.0, Role::Sin)
    }

    /// The algebraic constant √p of a prime `p`; `None` for any other number (the normal form
    /// writes √n of a squarefree n as the product of the roots of its primes).
    pub fn sqrt(p: u32) -> Option<Var> {
        crate::algebra::radical::is_prime_u64(u64::from(p)).then(|| Var::from_parts(p, Role::Sqrt))
    }

    /// A variable from its raw parts, for the algebra's own use: the caller keeps the invariant.
    pub(crate) const fn from_parts(index: u32, role: Role) -> Var {
        Var { index, role }
    }

    /// The variable of the same symbol with another role (`cos q` of `sin q`).
    ///
    /// # Panics
    /// If either the variable or the role is √n.
    pub(crate) fn with_role(self, role: Role) -> Var {
        assert!(
            self.role != Role::Sqrt && role != Role::Sqrt,
            "a √ atom has no sibling roles"
        );
        Var::from_parts(self.index, role)
    }

    /// The raw index (symbol number or radicand), for hashing and sampling inside the algebra.
    pub(crate) const fn raw(self) -> u32 {
        self.index
    }

    /// What the variable stands for.
    pub fn role(self) -> Role {
        self.role
    }

    /// The symbol the variable is made of (the coordinate of `cos q`), `None` for √n.
    pub fn symbol(self) -> Option<SymbolId> {
        match self.role {
            Role::Sqrt => None,
            _ => Some(SymbolId(self.index)),
        }
    }

    /// The radicand p of √p, `None` for a variable made of a symbol.
    pub fn radicand(self) -> Option<u32> {
        (self.role == Role::Sqrt).then_some(self.index)
    }

    /// Whether both variables are made of one symbol (`q`, `cos q`, `sin q`); never for √n.
    pub fn same_symbol(self, other: Var) -> bool {
        self.symbol().is_some() && self.symbol() == other.symbol()
    }

    /// Whether the atom satisfies a quadratic relation (sin² = 1 − cos², (√n)² = n) and is kept
    /// at exponent 0 or 1.
    pub fn is_algebraic(self) -> bool {
        matches!(self.role, Role::Sin | Role::Sqrt)
    }
}

/// A typed handle for one symbol of a [`Symbols`] table: its position in declaration order.
///
/// Handles are made by the table ([`Symbols::add`], [`Symbols::id`], [`Symbols::iter`]), so a
/// handle names a symbol of the table that made it. The derived order is the declaration order,
/// which is the canonical variable order.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub struct SymbolId(u32);

impl SymbolId {
    /// The handle of the symbol at a position, `None` beyond the `u32` range.
    pub(crate) fn new(index: usize) -> Option<SymbolId> {
        u32::try_from(index).ok().map(SymbolId)
    }

    /// The handle from its raw number (as stored in a variable or an embedded description).
    pub(crate) const fn from_raw(raw: u32) -> SymbolId {
        SymbolId(raw)
    }

    /// The symbol's position in its table (declaration order).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl std::fmt::Display for SymbolId {
    /// The position, as written in an embedded description.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// What a named symbol is in a model.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum SymbolKind {
    /// A parameter of the model (a struct field).
    Parameter,
    /// A generalized coordinate q_i.
    Coordinate,
    /// The velocity q̇_i of the given coordinate.
    Velocity(SymbolId),
    /// The acceleration q̈_i of the given coordinate.
    Acceleration(SymbolId),
    /// A pseudovelocity ν_α.
    Pseudovelocity,
    /// The derivative ν̇_α of the given pseudovelocity.
    PseudoAcceleration(SymbolId),
    /// The formal canonical momentum p_i conjugate to the given coordinate.
    Momentum(SymbolId),
    /// An input (a control such as a motor voltage): a struct field like a parameter, but kept
    /// apart from the parameters in analyses (steady motions are families in the inputs).
    Input,
    /// Any other symbol (a free variable of a formula).
    Other,
}

/// Sign assumption of a symbol.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Sign {
    /// Real, no sign known.
    Real,
    /// Real and nonzero.
    NonZero,
    /// Real and strictly positive.
    Positive,
}

/// One named symbol.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Symbol {
    /// The identifier used in the ASCII form and in model descriptions.
    pub name: String,
    /// Unicode display (Λ, ν₁, θ̇ …).
    pub unicode: String,
    /// LaTeX display (`\Lambda`, `\nu_{1}` …).
    pub latex: String,
    /// What the symbol is.
    pub kind: SymbolKind,
    /// Its sign assumption.
    pub sign: Sign,
}

/// The table of symbols of one model: names, displays, kinds and sign assumptions.
///
/// Invariant: names are unique; handles are positions in declaration order, which is the
/// canonical variable order and therefore the order of factors in printed monomials.
#[derive(Clone, Default, PartialEq, Eq, Debug)]
pub struct Symbols {
    list: Vec<Symbol>,
    by_name: BTreeMap<String, SymbolId>,
}

impl Symbols {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a symbol with displays derived from its name (Greek names become Greek letters,
    /// trailing digits become subscripts). Returns its handle, or the existing handle when a
    /// symbol of that name is already present.
    ///
    /// # Panics
    /// If the table already holds more than `u32::MAX` symbols.
    pub fn add(&mut self, name: &str, kind: SymbolKind, sign: Sign) -> SymbolId {
        let (unicode, latex) = default_display(name);
        self.add_with_display(name, &unicode, &latex, kind, sign)
    }

    /// Adds a symbol with explicit displays. Returns the existing handle if the name is taken.
    ///
    /// # Panics
    /// If the table already holds more than `u32::MAX` symbols.
    pub fn add_with_display(
        &mut self,
        name: &str,
        unicode: &str,
        latex: &str,
        kind: SymbolKind,
        sign: Sign,
    ) -> SymbolId {
        if let Some(&i) = self.by_name.get(name) {
            return i;
        }
        let i =
            SymbolId::new(self.list.len()).expect("a symbol table holds at most u32::MAX symbols");
        self.list.push(Symbol {
            name: name.to_string(),
            unicode: unicode.to_string(),
            latex: latex.to_string(),
            kind,
            sign,
        });
        self.by_name.insert(name.to_string(), i);
        i
    }

    /// The handle of a named symbol.
    pub fn id(&self, name: &str) -> Option<SymbolId> {
        self.by_name.get(name).copied()
    }

    /// The symbol of a handle.
    ///
    /// # Panics
    /// If the handle is not of this table.
    pub fn get(&self, id: SymbolId) -> &Symbol {
        &self.list[id.index()]
    }

    /// The name of the symbol of a handle.
    ///
    /// # Panics
    /// If the handle is not of this table.
    pub fn name_of(&self, id: SymbolId) -> &str {
        &self.get(id).name
    }

    /// The symbol a variable is made of (the coordinate of `cos q`), `None` for an algebraic
    /// constant √n or a handle that is not of this table.
    pub fn of_var(&self, v: Var) -> Option<&Symbol> {
        v.symbol().and_then(|id| self.list.get(id.index()))
    }

    /// The symbol a variable is made of, for a variable known not to be √n.
    ///
    /// # Panics
    /// If the variable is an algebraic constant √n, or its symbol is not of this table.
    pub fn get_var(&self, v: Var) -> &Symbol {
        self.of_var(v)
            .expect("the variable is a symbol of this table or its trigonometric atom, not √n")
    }

    /// All symbols in declaration order.
    pub fn iter(&self) -> impl Iterator<Item = (SymbolId, &Symbol)> {
        self.list
            .iter()
            .enumerate()
            .map(|(i, s)| (SymbolId(i as u32), s))
    }

    /// Number of symbols.
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// Whether the table is empty.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// The ring variable of a symbol: `NonZero` role when the symbol is declared nonzero or
    /// positive, `Real` otherwise.
    ///
    /// # Panics
    /// If the handle is not of this table.
    pub fn var(&self, id: SymbolId) -> Var {
        let role = match self.get(id).sign {
            Sign::Real => Role::Real,
            Sign::NonZero | Sign::Positive => Role::NonZero,
        };
        Var::from_parts(id.0, role)
    }

    /// The ring variable of a named symbol.
    pub fn var_named(&self, name: &str) -> Option<Var> {
        self.id(name).map(|i| self.var(i))
    }
}

const GREEK: [(&str, &str); 40] = [
    ("alpha", "α"),
    ("beta", "β"),
    ("gamma", "γ"),
    ("delta", "δ"),
    ("epsilon", "ε"),
    ("zeta", "ζ"),
    ("eta", "η"),
    ("theta", "θ"),
    ("iota", "ι"),
    ("kappa", "κ"),
    ("lambda", "λ"),
    ("mu", "μ"),
    ("nu", "ν"),
    ("xi", "ξ"),
    ("pi", "π"),
    ("rho", "ρ"),
    ("sigma", "σ"),
    ("tau", "τ"),
    ("upsilon", "υ"),
    ("phi", "φ"),
    ("chi", "χ"),
    ("psi", "ψ"),
    ("omega", "ω"),
    ("Gamma", "Γ"),
    ("Delta", "Δ"),
    ("Theta", "Θ"),
    ("Lambda", "Λ"),
    ("Xi", "Ξ"),
    ("Pi", "Π"),
    ("Sigma", "Σ"),
    ("Upsilon", "Υ"),
    ("Phi", "Φ"),
    ("Psi", "Ψ"),
    ("Omega", "Ω"),
    ("varphi", "φ"),
    ("vartheta", "ϑ"),
    ("varrho", "ϱ"),
    ("varsigma", "ς"),
    ("varepsilon", "ε"),
    ("ell", "ℓ"),
];

const SUBSCRIPT_DIGITS: [char; 10] = ['₀', '₁', '₂', '₃', '₄', '₅', '₆', '₇', '₈', '₉'];

/// Decimal digits as Unicode subscripts (`"12"` → `₁₂`); other characters are kept.
pub fn subscript_digits(digits: &str) -> String {
    digits
        .chars()
        .map(|c| match c.to_digit(10) {
            Some(d) => SUBSCRIPT_DIGITS[d as usize],
            None => c,
        })
        .collect()
}

/// Unicode and LaTeX displays of an identifier: a Greek letter name becomes the letter, trailing
/// digits or a `_suffix` become a subscript (`nu1` → ν₁ / `\nu_{1}`, `I_S` → I_S / `I_{S}`).
pub fn default_display(name: &str) -> (String, String) {
    // A raw identifier displays without its prefix: `r#type` is shown as type.
    let name = name.strip_prefix("r#").unwrap_or(name);
    let (stem, sub) = match name.find('_') {
        Some(k) if k > 0 && k + 1 < name.len() => (&name[..k], Some(&name[k + 1..])),
        _ => {
            let cut = name.trim_end_matches(|c: char| c.is_ascii_digit()).len();
            if cut > 0 && cut < name.len() {
                (&name[..cut], Some(&name[cut..]))
            } else {
                (name, None)
            }
        }
    };
    let (u_stem, l_stem) = match GREEK.iter().find(|(n, _)| *n == stem) {
        Some((n, g)) => (g.to_string(), format!("\\{n}")),
        None => (stem.to_string(), stem.to_string()),
    };
    match sub {
        None => (u_stem, l_stem),
        Some(s) => {
            let (u_sub, l_sub) = default_display(s);
            let unicode = if s.chars().all(|c| c.is_ascii_digit()) {
                format!("{u_stem}{}", subscript_digits(s))
            } else {
                format!("{u_stem}_{u_sub}")
            };
            (unicode, format!("{l_stem}_{{{l_sub}}}"))
        }
    }
}
