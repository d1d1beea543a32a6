//! The verdict (SPEC 6 "Verdict"): can the polygon be rotated endlessly by robust finger
//! tracking, with a certificate or a proof?
//!
//! - [`Verdict::Rotatable`] only with a certificate: a feasible closed walk
//!   ([`RobustCycle`]) found by the search;
//! - [`Verdict::NotRotatable`] only with a proof: no strict pairs, an acyclic same-sense
//!   step graph, or an empty greatest fixed point of the feasibility map (see
//!   [`crate::cycle::search_cycles`]);
//! - [`Verdict::Unknown`] otherwise, naming the bound or budget that stopped the search.
//!
//! The paper's linear-time claim covers only a necessary condition (a cycle in the step
//! graph); [`Analysis::cost`] reports what the decision really cost.
//!
//! Scale: every decision is invariant under scaling, the f64 metric formulas are not (they
//! under- or overflow far from scale 1), so a polygon whose coordinates leave
//! [`crate::polygon::WELL_SCALED_RANGE`] is analysed on an exactly rescaled copy
//! ([`rescaled`]: a power of two) and its certificate's lengths are scaled back.

use crate::cycle::{search_cycles, Proof, RobustCycle, SearchOptions, SearchStats};
use crate::error::Result;
use crate::polygon::Polygon;
use std::fmt;

/// Options of [`analyze`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AnalysisOptions {
    /// Longest closed walk searched (default 9).
    pub max_length: usize,
    /// Bound on the search's expansions (`None`: [`crate::cycle::DEFAULT_SEARCH_BUDGET`]).
    pub budget: Option<u64>,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        AnalysisOptions {
            max_length: 9,
            budget: None,
        }
    }
}

/// The answer of [`analyze`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Verdict {
    /// An endless robust rotation exists: [`Analysis::cycle`] certifies it.
    Rotatable,
    /// No endless robust rotation exists (proven).
    NotRotatable,
    /// Not decided within the bounds; [`Analysis::reason`] names the bound.
    Unknown,
}

impl Verdict {
    /// The Python name: `"rotatable"`, `"not_rotatable"` or `"unknown"`.
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::analysis::Verdict;
    /// assert_eq!(Verdict::NotRotatable.as_str(), "not_rotatable");
    /// ```
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Rotatable => "rotatable",
            Verdict::NotRotatable => "not_rotatable",
            Verdict::Unknown => "unknown",
        }
    }

    /// The batch code (SPEC 9): 0 not_rotatable, 1 rotatable, 2 unknown.
    pub fn code(self) -> u8 {
        match self {
            Verdict::NotRotatable => 0,
            Verdict::Rotatable => 1,
            Verdict::Unknown => 2,
        }
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Why the verdict is what it is: one of a documented set of codes, each with a sentence
/// ([`Reason::code`], [`Reason::sentence`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Reason {
    /// `cycle_found` (rotatable): a feasible closed walk of the step graph was found and
    /// certified.
    CycleFound,
    /// `no_strict_pairs` (not rotatable): no two edges form a strict pair, so not a single
    /// robust step exists.
    NoStrictPairs,
    /// `acyclic_step_graph` (not rotatable): the same-sense step graph, after compatibility
    /// pruning, has no closed walk (Tarjan's strongly connected components are all trivial).
    AcyclicStepGraph,
    /// `empty_fixed_point` (not rotatable): the greatest fixed point of the feasibility map
    /// on (step, landing distance) states is empty, so every run stops after finitely many
    /// steps.
    EmptyFixedPoint,
    /// `search_bound` (unknown): no feasible closed walk of length at most `max_length`
    /// exists, and no proof excludes longer ones.
    SearchBound {
        /// The length bound searched.
        max_length: usize,
    },
    /// `budget_exhausted` (unknown): the search stopped after `budget` expansions without
    /// finding a cycle.
    BudgetExhausted {
        /// The expansion budget.
        budget: u64,
    },
    /// `exact_budget_exhausted` (unknown): some exact comparison exceeded its work budget,
    /// so a walk could neither be certified nor excluded.
    ExactBudgetExhausted,
}

impl Reason {
    /// The stable code of the reason (snake case).
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::analysis::Reason;
    /// assert_eq!(Reason::SearchBound { max_length: 9 }.code(), "search_bound");
    /// ```
    pub fn code(&self) -> &'static str {
        match self {
            Reason::CycleFound => "cycle_found",
            Reason::NoStrictPairs => "no_strict_pairs",
            Reason::AcyclicStepGraph => "acyclic_step_graph",
            Reason::EmptyFixedPoint => "empty_fixed_point",
            Reason::SearchBound { .. } => "search_bound",
            Reason::BudgetExhausted { .. } => "budget_exhausted",
            Reason::ExactBudgetExhausted => "exact_budget_exhausted",
        }
    }

    /// One sentence explaining the reason.
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::analysis::Reason;
    /// assert!(Reason::BudgetExhausted { budget: 10 }.sentence().contains("10 expansions"));
    /// ```
    pub fn sentence(&self) -> String {
        match self {
            Reason::CycleFound => {
                "a feasible closed walk of the step graph was found and certified".to_string()
            }
            Reason::NoStrictPairs => {
                "no two edges form a strict pair, so no robust step exists".to_string()
            }
            Reason::AcyclicStepGraph => "the same-sense step graph has no closed walk after \
                                         compatibility pruning"
                .to_string(),
            Reason::EmptyFixedPoint => "the greatest fixed point of the feasibility map on \
                                        (step, landing distance) states is empty: every run \
                                        stops"
                .to_string(),
            Reason::SearchBound { max_length } => format!(
                "no feasible closed walk of length at most {max_length} exists and no proof \
                 excludes longer ones"
            ),
            Reason::BudgetExhausted { budget } => {
                format!("the search stopped after {budget} expansions without finding a cycle")
            }
            Reason::ExactBudgetExhausted => "an exact comparison exceeded its work budget, so \
                                             some walk was neither certified nor excluded"
                .to_string(),
        }
    }

    /// The verdict this reason supports.
    pub fn verdict(&self) -> Verdict {
        match self {
            Reason::CycleFound => Verdict::Rotatable,
            Reason::NoStrictPairs | Reason::AcyclicStepGraph | Reason::EmptyFixedPoint => {
                Verdict::NotRotatable
            }
            _ => Verdict::Unknown,
        }
    }
}

impl fmt::Display for Reason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.code(), self.sentence())
    }
}

/// The result of [`analyze`].
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The verdict.
    pub verdict: Verdict,
    /// Why.
    pub reason: Reason,
    /// The certificate (the first of [`crate::cycle::find_robust_cycles`]) when rotatable.
    pub cycle: Option<RobustCycle>,
    /// Number of strict pairs.
    pub n_pairs: usize,
    /// Step graph nodes (ordered strict pairs).
    pub n_nodes: usize,
    /// Step graph arcs when `cost.compat_checked`; otherwise (an acyclic proof from the
    /// same-sense continuations alone) the continuations, of which the arcs are a subset
    /// (the Python `Analysis.n_arcs` then counts the arcs on first access).
    pub n_arcs: usize,
    /// The search's sizes and real cost (nodes expanded, exact fallbacks, fixed-point
    /// updates).
    pub cost: SearchStats,
}

/// Decides whether `p` can be rotated endlessly by robust finger tracking (SPEC 6):
/// rotatable only with a certificate, not rotatable only with a proof, unknown otherwise.
///
/// # Errors
/// [`crate::Error::InvalidInput`] when `max_length > 64`.
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, analysis::{analyze, AnalysisOptions, Verdict, Reason}};
/// let sq = Polygon::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
/// let a = analyze(&sq, &AnalysisOptions::default()).unwrap();
/// assert_eq!((a.verdict, a.reason), (Verdict::NotRotatable, Reason::NoStrictPairs));
/// let t = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
/// let a = analyze(&t, &AnalysisOptions::default()).unwrap();
/// assert_eq!(a.verdict, Verdict::Rotatable);
/// assert_eq!(a.cycle.unwrap().edges, vec![0, 2, 1]);
/// ```
pub fn analyze(p: &Polygon, opts: &AnalysisOptions) -> Result<Analysis> {
    let sopts = SearchOptions {
        max_length: opts.max_length,
        budget: opts.budget,
        // powers never come first and are feasible exactly when their roots are
        powers: false,
        ..SearchOptions::default()
    };
    // (a polygon far from scale 1 is analysed on its exactly rescaled copy, see [`rescaled`])
    let s = search_cycles(p, &sopts)?;
    let reason = if !s.cycles.is_empty() {
        Reason::CycleFound
    } else {
        match s.proof {
            Proof::NoStrictPairs => Reason::NoStrictPairs,
            Proof::AcyclicStepGraph => Reason::AcyclicStepGraph,
            Proof::EmptyFixedPoint => Reason::EmptyFixedPoint,
            Proof::None => {
                if s.budget_exhausted {
                    Reason::BudgetExhausted { budget: s.budget }
                } else if s.exact_incomplete {
                    Reason::ExactBudgetExhausted
                } else {
                    Reason::SearchBound {
                        max_length: opts.max_length,
                    }
                }
            }
        }
    };
    Ok(Analysis {
        verdict: reason.verdict(),
        reason,
        cycle: s.cycles.into_iter().next(),
        n_pairs: s.stats.n_pairs,
        n_nodes: s.stats.n_nodes,
        n_arcs: s.stats.n_arcs,
        cost: s.stats,
    })
}

/// `x * 2^k`, in steps of at most `2^1000` (exact whenever the result is a normal float or
/// exactly representable: the intermediate values lie between `x` and the result).
///
/// # Examples
/// ```
/// use fingertrack_core::analysis::scale_pow2;
/// assert_eq!(scale_pow2(3.0, -1075), f64::from_bits(2)); // 1.5 * 2^-1074 rounds to even
/// assert_eq!(scale_pow2(f64::from_bits(1), 1074), 1.0);
/// assert_eq!(scale_pow2(1.5, 2000), f64::INFINITY);
/// ```
pub fn scale_pow2(x: f64, k: i32) -> f64 {
    const UP: f64 = f64::from_bits((1023 + 1000) << 52); // 2^1000
    const DOWN: f64 = f64::from_bits((1023 - 1000) << 52); // 2^-1000
    let (mut x, mut k) = (x, k);
    while k > 1000 {
        x *= UP;
        k -= 1000;
    }
    while k < -1000 {
        x *= DOWN;
        k += 1000;
    }
    x * f64::from_bits(((1023 + k) as u64) << 52)
}

/// The binary exponent `e` of a positive finite `x = f 2^e`, `f` in `[1, 2)` (subnormals
/// included).
fn exponent(x: f64) -> i32 {
    let bits = x.to_bits();
    if (bits >> 52) == 0 {
        -1074 + (63 - bits.leading_zeros() as i32)
    } else {
        ((bits >> 52) as i32) - 1023
    }
}

/// Largest binary exponent [`rescaled`] gives a coordinate magnitude: `2^1000` leaves the
/// metric formulas a factor `2^23` of room below `f64::MAX`.
const HEADROOM_EXPONENT: i32 = 1000;

/// An exactly rescaled copy of a polygon that is not [`Polygon::is_well_scaled`]: every
/// coordinate multiplied by the power of two `2^k` that brings the largest coordinate
/// magnitude into `[1, 2)`, and `k`. For a polygon whose nonzero magnitudes span more than
/// the normal range from there (more than about `2^1022`), `k` is instead the smallest
/// scaling that keeps the smallest magnitude normal (exact), bounded so that the largest
/// stays below `2^1000`. `None`
/// when `p` is well scaled already, when no scaling helps (`k = 0`), or when the scaling
/// would not be exact.
///
/// Multiplying by a power of two is exact barring underflow and overflow, and every
/// decision of the analysis (orientation, pairability, compatibility, feasibility) is
/// invariant under scaling, so the copy has the same pairs, step graph and cycles; its
/// metric outputs are those of `p` times `2^k` (angles and the slack ratio unchanged). The
/// f64 metric formulas, which under- or overflow far from scale 1, are accurate on the copy.
///
/// # Examples
/// ```
/// use fingertrack_core::{Polygon, analysis::rescaled};
/// let s = 2f64.powi(-540);
/// let p = Polygon::new(&[[0.0, 0.0], [6.0 * s, 0.0], [2.0 * s, 5.0 * s]]).unwrap();
/// let (q, k) = rescaled(&p).unwrap();
/// assert_eq!(k, 538); // 6 * 2^-540 * 2^538 = 1.5
/// assert_eq!(q.vertices()[1].x, 1.5);
/// assert!(q.is_well_scaled());
/// let unit = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
/// assert!(rescaled(&unit).is_none());
/// ```
pub fn rescaled(p: &Polygon) -> Option<(Polygon, i32)> {
    if p.is_well_scaled() {
        return None;
    }
    // the largest and the smallest nonzero coordinate magnitudes
    let (mut m, mut small) = (0.0f64, f64::INFINITY);
    for v in p.vertices() {
        for x in [v.x.abs(), v.y.abs()] {
            m = m.max(x);
            if x > 0.0 {
                small = small.min(x);
            }
        }
    }
    if !(m > 0.0 && m.is_finite()) {
        return None;
    }
    // k brings m to [1, 2), unless the smallest magnitude would then leave the normal
    // range (and lose bits): then k is the smallest scaling that keeps it normal, and at
    // most the largest that keeps m below 2^HEADROOM_EXPONENT, so that the metric
    // formulas (doubled forms, sums of a few lengths) stay finite (the round trip below
    // checks exactness anyway)
    let k = (-exponent(m))
        .max(-1022 - exponent(small))
        .min(HEADROOM_EXPONENT - exponent(m));
    if k == 0 {
        return None;
    }
    let mut coords = Vec::with_capacity(p.n());
    for v in p.vertices() {
        let (x, y) = (scale_pow2(v.x, k), scale_pow2(v.y, k));
        if scale_pow2(x, -k) != v.x || scale_pow2(y, -k) != v.y {
            return None; // not exact (underflow)
        }
        coords.push([x, y]);
    }
    // the same canonical vertices, so the same edge indices; validation cannot fail on an
    // exact copy of a valid polygon
    let q = Polygon::new(&coords).ok()?;
    (q.n() == p.n() && !q.input_reversed()).then_some((q, k))
}
