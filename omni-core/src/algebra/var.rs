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
/// Invariant: for `Cos`/`Sin` the index names a symbol of the table; for `Sqrt` it is the
/// radicand. The derived order (index, then role) is the canonical variable order.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub struct Var {
    /// Symbol index in the table (or radicand for [`Role::Sqrt`]).
    pub index: u32,
    /// What the variable stands for.
    pub role: Role,
}

impl Var {
    /// Whether the atom satisfies a quadratic relation (sin² = 1 − cos², (√n)² = n) and is kept
    /// at exponent 0 or 1.
    pub fn is_algebraic(self) -> bool {
        matches!(self.role, Role::Sin | Role::Sqrt)
    }
}

/// What a named symbol is in a model.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum SymbolKind {
    /// A parameter of the model (a struct field).
    Parameter,
    /// A generalized coordinate q_i.
    Coordinate,
    /// The velocity q̇_i of the coordinate with the given symbol index.
    Velocity(u32),
    /// The acceleration q̈_i of the coordinate with the given symbol index.
    Acceleration(u32),
    /// A pseudovelocity ν_α.
    Pseudovelocity,
    /// The derivative ν̇_α of the pseudovelocity with the given symbol index.
    PseudoAcceleration(u32),
    /// The formal canonical momentum p_i conjugate to the coordinate with the given index.
    Momentum(u32),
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
/// Invariant: names are unique; indices are positions in declaration order, which is the
/// canonical variable order and therefore the order of factors in printed monomials.
#[derive(Clone, Default, PartialEq, Eq, Debug)]
pub struct Symbols {
    list: Vec<Symbol>,
    by_name: BTreeMap<String, u32>,
}

impl Symbols {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a symbol with displays derived from its name (Greek names become Greek letters,
    /// trailing digits become subscripts). Returns its index, or the existing index when a
    /// symbol of that name is already present.
    pub fn add(&mut self, name: &str, kind: SymbolKind, sign: Sign) -> u32 {
        let (unicode, latex) = default_display(name);
        self.add_with_display(name, &unicode, &latex, kind, sign)
    }

    /// Adds a symbol with explicit displays. Returns the existing index if the name is taken.
    pub fn add_with_display(
        &mut self,
        name: &str,
        unicode: &str,
        latex: &str,
        kind: SymbolKind,
        sign: Sign,
    ) -> u32 {
        if let Some(&i) = self.by_name.get(name) {
            return i;
        }
        let i = self.list.len() as u32;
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

    /// The index of a named symbol.
    pub fn index(&self, name: &str) -> Option<u32> {
        self.by_name.get(name).copied()
    }

    /// The symbol at an index.
    ///
    /// # Panics
    /// If the index is not in the table.
    pub fn get(&self, index: u32) -> &Symbol {
        &self.list[index as usize]
    }

    /// All symbols in declaration order.
    pub fn iter(&self) -> impl Iterator<Item = (u32, &Symbol)> {
        self.list.iter().enumerate().map(|(i, s)| (i as u32, s))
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
    pub fn var(&self, index: u32) -> Var {
        let role = match self.get(index).sign {
            Sign::Real => Role::Real,
            Sign::NonZero | Sign::Positive => Role::NonZero,
        };
        Var { index, role }
    }

    /// The ring variable of a named symbol.
    pub fn var_named(&self, name: &str) -> Option<Var> {
        self.index(name).map(|i| self.var(i))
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
