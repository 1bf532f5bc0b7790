//! Harmonic indexing of a truncated Fourier series and the layout of harmonic-balance unknowns.
//!
//! A periodic signal is c₀ + Σ_{k} (a_k cos kΩt̄ + b_k sin kΩt̄) over the harmonics the layout holds.
//! The unknowns of an n-DOF system are stored coefficient-major: block j (n values, one per DOF)
//! holds coefficient j of the list [`HarmonicLayout::coefficients`].

use serde::{Deserialize, Serialize};

/// One Fourier coefficient of the truncated series.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Coefficient {
    /// The mean value c₀.
    Constant,
    /// a_k, the coefficient of cos kΩt̄.
    Cos(usize),
    /// b_k, the coefficient of sin kΩt̄.
    Sin(usize),
}

impl Coefficient {
    /// The harmonic order k (0 for the mean).
    pub fn order(self) -> usize {
        match self {
            Coefficient::Constant => 0,
            Coefficient::Cos(k) | Coefficient::Sin(k) => k,
        }
    }
}

/// Which harmonics 0..=H a harmonic-balance ansatz holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct HarmonicLayout {
    /// Highest harmonic H.
    pub max_harmonic: usize,
    /// Odd harmonics only (no mean): right for odd forces with no static load, and never assumed.
    pub odd_only: bool,
}

impl HarmonicLayout {
    /// The paper's first approximation (Eq. 11): ū = Ū₁ cos Ωt̄ + Ū₂ sin Ωt̄.
    pub const FIRST: HarmonicLayout = HarmonicLayout {
        max_harmonic: 1,
        odd_only: true,
    };

    /// The coefficients held, in storage order: c₀ (unless odd-only), then a_k, b_k for each k.
    pub fn coefficients(&self) -> Vec<Coefficient> {
        let mut list = Vec::with_capacity(self.len());
        if !self.odd_only {
            list.push(Coefficient::Constant);
        }
        for k in (1..=self.max_harmonic).filter(|k| !self.odd_only || k % 2 == 1) {
            list.push(Coefficient::Cos(k));
            list.push(Coefficient::Sin(k));
        }
        list
    }

    /// Number of coefficients per DOF.
    pub fn len(&self) -> usize {
        let harmonics = if self.odd_only {
            self.max_harmonic.div_ceil(2)
        } else {
            self.max_harmonic
        };
        2 * harmonics + usize::from(!self.odd_only)
    }

    /// True when the layout holds no coefficient (H = 0 with odd harmonics only).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Position of a coefficient in storage order, if the layout holds it.
    pub fn index_of(&self, coefficient: Coefficient) -> Option<usize> {
        self.coefficients().iter().position(|c| *c == coefficient)
    }
}
