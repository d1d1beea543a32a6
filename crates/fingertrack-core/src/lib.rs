//! # fingertrack-core
//!
//! Finger tracking, the planar in-hand rotation method of Rus, "On Dexterous Rotations of
//! Polygons" (1992), as exact computational geometry. Pure Rust; the Python package
//! `fingertrack` wraps it.
//!
//! | concept | paper | module |
//! |---|---|---|
//! | validated counter-clockwise polygon | Sec. 3 | [`polygon`] |
//! | every orientation / side decision (exact) | - | [`predicates`], [`numeric`] |
//! | edge shadows, extended shadow polygon | Defs 3.1, 3.2 | [`shadow`] |
//! | wedge of a pair: apex, rays, exact pairing predicates | Defs 3.3, Prop 3.2 | [`wedge`] |
//! | pairing graph (literal, strict), weights | Defs 3.3, 3.4, 3.6, Prop 3.2 | [`pairing`] |
//! | step graph, robust cycles, certificates | Defs 3.5, 3.6, Thm 3.7 | [`cycle`] |
//! | verdict (rotatable / not rotatable / unknown) with certificate or proof | Thm 3.7 | [`analysis`] |
//! | seeded test polygons: random convex (Valtr), arc over a long edge, pizza slice | SPEC 4, 5, 9 | [`random`] |
//! | grips: centre, apex, circle, pose, icr, pusher, sense, one-step limits, blocking | Props 2.1-2.8, 2.12, Cor 2.13 | [`grip`] |
//!
//! Conventions (SPEC 1): x right, y up, angles counter-clockwise; edge `e_i = (v_i, v_{i+1})`
//! with inward normal `perp(t_i)`.
#![warn(missing_docs)]

pub mod analysis;
pub mod cycle;
pub mod error;
pub mod geometry;
pub mod grip;
pub mod numeric;
pub mod pairing;
pub mod polygon;
pub mod predicates;
pub mod random;
pub mod shadow;
pub mod wedge;

pub use error::{Error, Result};
pub use polygon::{Polygon, PolygonOptions};
