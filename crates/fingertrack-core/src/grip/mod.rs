//! Grips and one-step finger tracking (paper Section 2, SPEC 3).
//!
//! A [`Grip`] is two fixed contacts `F_i` on edge `e_i`, `F_j` on edge `e_j` (world points,
//! fixed during a step) and a tracker on edge `e_k`, on any polygon. Everything follows from
//! the **reduced model** (FINDINGS section 0): in the object frame the grip centre `g` turns
//! about the apex `V = line_i ∩ line_j` by the same signed angle as the object, at constant
//! distance `rho = |V g|`; the three contacts are the feet of `g` on the three edge lines; a
//! configuration is valid while every foot lies on its closed edge.
//!
//! | concept | paper | file |
//! |---|---|---|
//! | validation, grip centre, apex, circle | Prop 2.1, Cor 2.2 | [`mod.rs`](self) |
//! | pose, contacts, corrected closed form | Prop 2.4 (corrected) | [`pose`] |
//! | instantaneous centre | Props 2.3, 2.5 | [`icr`] |
//! | pusher's circle | Prop 2.6, Cor 2.7 | [`pusher`] |
//! | sense of a push | Prop 2.8 | [`sense`] |
//! | exact one-step limits, with the reason | Sec. 2.4, FINDINGS 6 | [`limits`] |
//! | robust termination ("blocking") | Prop 2.12, Cor 2.13 (corrected) | [`block`] |
//!
//! Every decision (which edge, at a vertex or not, which way a foot moves) is exact
//! (`exact.rs`, over [`crate::numeric::filtered_sign`]); angles and points are f64.

mod exact;

pub mod block;
pub mod icr;
pub mod limits;
pub mod pose;
pub mod pusher;
pub mod sense;

pub use block::BlockEvent;
pub use limits::{EdgeEnd, LimitReason, Limits, OneStepLimit};
pub use pose::Pose;

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use crate::error::{Error, Result};
use crate::geometry::{Point, Vector};
use crate::polygon::Polygon;
use crate::predicates::{cross_sign, on_segment};
use exact::{ExactPoint, Inputs, Query, Which};

/// Default of [`GripOptions::on_edge_tol`]: a contact within `1e-12` of the edge length
/// from its edge is projected onto it.
pub const DEFAULT_ON_EDGE_TOL: f64 = 1e-12;

/// Default of [`GripOptions::angle_tol`].
pub const DEFAULT_ANGLE_TOL: f64 = 1e-12;

/// Options of [`Grip::with_options`] and [`Grip::with_centre`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GripOptions {
    /// Relative tolerance (a multiple of the edge length) within which a contact point that
    /// is not exactly on its closed edge is projected onto it; farther is
    /// [`Error::InvalidGrip`]. SPEC 7: TV1's `Q = (0.9, 2.25)` is `1e-16` off `AC` in binary.
    /// The same tolerance decides whether the grip centre sits on a fixed contact.
    pub on_edge_tol: f64,
    /// Relative tolerance within which two event angles of a step (the blocking event and
    /// the one-step limit) count as simultaneous, so that the block is reached with the
    /// limiting contact at the end of its edge. It matters only for certified cycles whose
    /// tracker runs exactly from vertex to vertex (f64 cannot order such events).
    pub angle_tol: f64,
}

impl Default for GripOptions {
    fn default() -> Self {
        GripOptions {
            on_edge_tol: DEFAULT_ON_EDGE_TOL,
            angle_tol: DEFAULT_ANGLE_TOL,
        }
    }
}

/// Direction of a rotation: `Ccw` means the object angle `phi` increases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Direction {
    /// Counter-clockwise (`phi` increases).
    Ccw,
    /// Clockwise (`phi` decreases).
    Cw,
}

impl Direction {
    /// `+1.0` for `Ccw`, `-1.0` for `Cw`.
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::grip::Direction;
    /// assert_eq!(Direction::Cw.sign(), -1.0);
    /// ```
    pub fn sign(self) -> f64 {
        match self {
            Direction::Ccw => 1.0,
            Direction::Cw => -1.0,
        }
    }

    fn sign_i8(self) -> i8 {
        match self {
            Direction::Ccw => 1,
            Direction::Cw => -1,
        }
    }

    /// The name used by the Python API: `"ccw"` or `"cw"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Direction::Ccw => "ccw",
            Direction::Cw => "cw",
        }
    }
}

impl fmt::Display for Direction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Direction {
    type Err = Error;

    /// Parses `"ccw"` or `"cw"`.
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::grip::Direction;
    /// assert_eq!("ccw".parse::<Direction>().unwrap(), Direction::Ccw);
    /// assert!("up".parse::<Direction>().is_err());
    /// ```
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "ccw" => Ok(Direction::Ccw),
            "cw" => Ok(Direction::Cw),
            other => Err(Error::InvalidInput(format!(
                "direction must be \"ccw\" or \"cw\", got {other:?}"
            ))),
        }
    }
}

/// The role of a contact in a grip; also the row of [`Grip::contacts`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Role {
    /// The first fixed contact (`F_i` on `e_i`).
    Fixed0,
    /// The second fixed contact (`F_j` on `e_j`).
    Fixed1,
    /// The tracking finger (on `e_k`, at the foot of the grip centre).
    Tracker,
}

impl Role {
    /// The three roles in row order.
    pub const ALL: [Role; 3] = [Role::Fixed0, Role::Fixed1, Role::Tracker];

    /// Row index: 0, 1, 2.
    pub fn index(self) -> usize {
        match self {
            Role::Fixed0 => 0,
            Role::Fixed1 => 1,
            Role::Tracker => 2,
        }
    }

    /// `"fixed0"`, `"fixed1"` or `"tracker"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Role::Fixed0 => "fixed0",
            Role::Fixed1 => "fixed1",
            Role::Tracker => "tracker",
        }
    }

    fn which(self) -> Which {
        match self {
            Role::Fixed0 => Which::I,
            Role::Fixed1 => Which::J,
            Role::Tracker => Which::K,
        }
    }
}

/// A fixed contact of a grip after validation: its edge and its point (projected onto the
/// edge when it was within [`GripOptions::on_edge_tol`] of it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Canonical edge index.
    pub edge: usize,
    /// World point at pose 0 (on the closed edge).
    pub point: Point,
    exact: ExactPoint,
}

/// A grip: two fixed contacts and a tracker edge (SPEC 3), validated.
///
/// # Examples
/// TV1: triangle A(0,0), B(6,0), C(2,5), P = (2.5, 0) on AB (edge 0), Q = (0.9, 2.25) on
/// CA (edge 2), tracker on BC (edge 1).
/// ```
/// use fingertrack_core::{Polygon, geometry::Point, grip::{Grip, Direction}};
/// let tri = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
/// let g = Grip::new(&tri, [(0, Point::new(2.5, 0.0)), (2, Point::new(0.9, 2.25))], 1).unwrap();
/// assert!((g.centre() - Point::new(2.5, 1.61)).norm() < 1e-12);
/// assert_eq!(g.apex(), Point::new(0.0, 0.0));
/// let (_, r) = g.circle();
/// assert!((r - 1.486783440854787).abs() < 1e-12);
/// let cw = g.block_angle(Direction::Cw).unwrap();
/// assert!((cw.angle - 0.5721457237473444).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct Grip {
    polygon: Arc<Polygon>,
    fixed: [Contact; 2],
    tracker: usize,
    centre: Point,
    apex: Point,
    /// `g - V` at pose 0.
    w0: Vector,
    rho: f64,
    inputs: Inputs,
    opts: GripOptions,
}

impl Grip {
    /// Validates a grip with default options (SPEC 3, 7, 9).
    ///
    /// `fixed` are `(edge, world point at pose 0)`; the object frame is the world frame at
    /// pose 0.
    ///
    /// # Errors
    /// [`Error::InvalidGrip`] naming the bad value: an edge index out of range, equal fixed
    /// edges, a tracker edge equal to a fixed edge, a contact off its edge (farther than
    /// `on_edge_tol`), parallel fixed edges, inward normals that do not positively span the
    /// plane, `rho = 0` (grip centre at the apex), the tracker's foot off its edge at pose 0.
    pub fn new(polygon: &Polygon, fixed: [(usize, Point); 2], tracker: usize) -> Result<Self> {
        Self::with_options(
            Arc::new(polygon.clone()),
            fixed,
            tracker,
            GripOptions::default(),
        )
    }

    /// Validates a grip on a shared polygon with the given options.
    ///
    /// # Errors
    /// As [`Grip::new`]; [`Error::InvalidInput`] for a negative or non-finite tolerance.
    ///
    /// # Examples
    /// ```
    /// use std::sync::Arc;
    /// use fingertrack_core::{Polygon, Error, geometry::Point, grip::{Grip, GripOptions}};
    /// let tri = Arc::new(Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap());
    /// let off = [(0, Point::new(2.5, 1e-3)), (2, Point::new(0.9, 2.25))];
    /// let err = Grip::with_options(tri.clone(), off, 1, GripOptions::default()).unwrap_err();
    /// assert!(matches!(err, Error::InvalidGrip(_)));
    /// let loose = GripOptions { on_edge_tol: 1e-3, ..GripOptions::default() };
    /// assert!(Grip::with_options(tri, off, 1, loose).is_ok());
    /// ```
    pub fn with_options(
        polygon: Arc<Polygon>,
        fixed: [(usize, Point); 2],
        tracker: usize,
        opts: GripOptions,
    ) -> Result<Self> {
        let (i, j, k) = check_indices(&polygon, [fixed[0].0, fixed[1].0], tracker, &opts)?;
        let c0 = make_contact(&polygon, i, fixed[0].1, opts.on_edge_tol, "first fixed")?;
        let c1 = make_contact(&polygon, j, fixed[1].1, opts.on_edge_tol, "second fixed")?;
        check_edges(&polygon, i, j, k)?;
        let inputs = Inputs::new(
            polygon.edge(i),
            c0.exact,
            polygon.edge(j),
            c1.exact,
            polygon.edge(k),
        );
        Self::build(polygon, [c0, c1], k, inputs, opts, false)
    }

    /// A grip given by its **grip centre** `g` (pose 0) and its edges: the fixed contacts are
    /// the feet of `g` on the fixed edges and the tracker sits at its foot on `tracker`.
    ///
    /// This is the form a protocol uses from one step to the next (the reduced model's state
    /// is the grip centre). It is also the well-conditioned one: with nearly parallel fixed
    /// edges the centre of two given contacts moves far under a rounding of the contacts,
    /// while the contacts of a given centre do not.
    ///
    /// # Errors
    /// As [`Grip::new`]; a foot off its edge by more than `on_edge_tol` times the edge
    /// length (feet within it are clamped onto the edge).
    ///
    /// # Examples
    /// ```
    /// use std::sync::Arc;
    /// use fingertrack_core::{Polygon, geometry::Point, grip::{Grip, GripOptions, Direction}};
    /// let tri = Arc::new(Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap());
    /// // TV3: the grip centre at the incircle touch point of AB, fixed on AB and CA
    /// let x0 = Point::new(2.491020284850828, 0.0);
    /// let g = Grip::with_centre(tri, x0, [0, 2], 1, GripOptions::default()).unwrap();
    /// let b = g.block_angle(Direction::Ccw).unwrap(); // the apex angle A
    /// assert!((b.angle - 1.1902899496825317).abs() < 1e-12);
    /// ```
    pub fn with_centre(
        polygon: Arc<Polygon>,
        centre: Point,
        fixed_edges: [usize; 2],
        tracker: usize,
        opts: GripOptions,
    ) -> Result<Self> {
        if !(centre.x.is_finite() && centre.y.is_finite()) {
            return Err(Error::InvalidGrip(format!(
                "the grip centre ({}, {}) is not finite",
                centre.x, centre.y
            )));
        }
        let (i, j, k) = check_indices(&polygon, fixed_edges, tracker, &opts)?;
        check_edges(&polygon, i, j, k)?;
        let inputs =
            Inputs::with_centre(polygon.edge(i), polygon.edge(j), polygon.edge(k), &centre);
        let mut feet = [None, None];
        for (m, (e, which, what)) in [(i, Which::I, "first fixed"), (j, Which::J, "second fixed")]
            .into_iter()
            .enumerate()
        {
            let s = clamped_foot(&polygon, &inputs, e, which, &centre, opts.on_edge_tol, what)?;
            let (a, b) = polygon.edge(e);
            let (base, s) = if s == 0.0 {
                (*a, 0.0)
            } else if s == 1.0 {
                (*b, 0.0)
            } else {
                (*a, s)
            };
            let point = if s == 0.0 { base } else { a + (b - a) * s };
            feet[m] = Some(Contact {
                edge: e,
                point,
                exact: ExactPoint { base, s },
            });
        }
        clamped_foot(
            &polygon,
            &inputs,
            k,
            Which::K,
            &centre,
            opts.on_edge_tol,
            "tracker",
        )?;
        let fixed = [feet[0].take(), feet[1].take()];
        match fixed {
            [Some(c0), Some(c1)] => Self::build(polygon, [c0, c1], k, inputs, opts, true),
            _ => Err(Error::InvalidGrip(
                "the fixed contacts could not be placed".into(),
            )),
        }
    }

    fn build(
        polygon: Arc<Polygon>,
        fixed: [Contact; 2],
        k: usize,
        inputs: Inputs,
        opts: GripOptions,
        centre_given: bool,
    ) -> Result<Self> {
        let (i, j) = (fixed[0].edge, fixed[1].edge);
        if inputs.sign(Query::WX) == 0 && inputs.sign(Query::WY) == 0 {
            return Err(Error::InvalidGrip(format!(
                "the grip centre coincides with the apex of edges {i} and {j} (rho = 0)"
            )));
        }
        // exact centre and apex, rounded once (far apexes of nearly parallel edges stay
        // accurate; an f64 intersection would cancel catastrophically)
        let (centre, apex) = inputs.centre_and_apex().ok_or_else(|| {
            Error::InvalidGrip(format!(
                "the apex of fixed edges {i} and {j} (or the grip centre) overflows f64"
            ))
        })?;
        let w0 = centre - apex;
        let rho = w0.x.hypot(w0.y); // no underflow of the square at tiny scales
        if !rho.is_finite() {
            return Err(Error::InvalidGrip(format!(
                "the apex of edges {i} and {j} is too far for f64 ({}, {})",
                apex.x, apex.y
            )));
        }
        let g = Grip {
            polygon,
            fixed,
            tracker: k,
            centre,
            apex,
            w0,
            rho,
            inputs,
            opts,
        };
        if !centre_given {
            // the tracker's foot must lie on its closed edge at pose 0 (exact)
            let from_start = g.sign_of(Query::FootFromStart(Which::K));
            let from_end = g.sign_of(Query::FootFromEnd(Which::K));
            if from_start < 0 || from_end > 0 {
                let m = g.foot(k, &centre);
                return Err(Error::InvalidGrip(format!(
                    "the tracker's foot ({}, {}) of the grip centre ({}, {}) lies off tracker edge {k}",
                    m.x, m.y, centre.x, centre.y
                )));
            }
        }
        Ok(g)
    }

    /// The polygon of the grip.
    pub fn polygon(&self) -> &Polygon {
        &self.polygon
    }

    /// The shared polygon (for building further grips without copying it).
    pub fn polygon_arc(&self) -> &Arc<Polygon> {
        &self.polygon
    }

    /// The validated fixed contacts, in the given order.
    pub fn fixed(&self) -> &[Contact; 2] {
        &self.fixed
    }

    /// The tracker's edge.
    pub fn tracker(&self) -> usize {
        self.tracker
    }

    /// The options the grip was built with.
    pub fn options(&self) -> GripOptions {
        self.opts
    }

    /// The edge of a role.
    pub fn edge_of(&self, role: Role) -> usize {
        match role {
            Role::Fixed0 => self.fixed[0].edge,
            Role::Fixed1 => self.fixed[1].edge,
            Role::Tracker => self.tracker,
        }
    }

    /// The three edges in row order (fixed, fixed, tracker).
    pub fn edges(&self) -> [usize; 3] {
        [self.fixed[0].edge, self.fixed[1].edge, self.tracker]
    }

    /// The **grip centre** `G` at pose 0: where the inward normal lines at the fixed contacts
    /// meet (SPEC 3).
    pub fn centre(&self) -> Point {
        self.centre
    }

    /// The **apex** `V = line_i ∩ line_j` of the fixed edges (the vertex `A` of Prop 2.1).
    pub fn apex(&self) -> Point {
        self.apex
    }

    /// `rho = |V G|`, constant during the step (Prop 2.1: `rho = 2r`).
    pub fn rho(&self) -> f64 {
        self.rho
    }

    /// The circle of **Prop 2.1** at pose 0: through `V`, `F_i`, `F_j`, `G`, with `VG` a
    /// diameter; `(centre, radius)`, `radius = |F_i F_j| / (2 sin A)`.
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::{Polygon, geometry::Point, grip::Grip};
    /// let tri = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
    /// let g = Grip::new(&tri, [(0, Point::new(2.5, 0.0)), (2, Point::new(0.9, 2.25))], 1).unwrap();
    /// let (c, r) = g.circle();
    /// assert!((c - Point::new(1.25, 0.805)).norm() < 1e-12 && (2.0 * r - g.rho()).abs() < 1e-12);
    /// ```
    pub fn circle(&self) -> (Point, f64) {
        (
            Point::from((self.apex.coords + self.centre.coords) * 0.5),
            0.5 * self.rho,
        )
    }

    /// The angle `A` of the wedge of the fixed edges at the apex (the angle between the two
    /// rays from `V` that carry the grip centre's feet), in `(0, pi)`.
    pub fn apex_angle(&self) -> f64 {
        // unit vectors first: at tiny scales the products of raw edge vectors underflow
        let di = unit(&self.dir(self.fixed[0].edge));
        let dj = unit(&self.dir(self.fixed[1].edge));
        let w = unit(&self.w0);
        // the rays from V towards the feet of g on the two lines
        let ui = di * di.dot(&w).signum();
        let uj = dj * dj.dot(&w).signum();
        crate::geometry::det(&ui, &uj).abs().atan2(ui.dot(&uj))
    }

    /// Exact sign of a grip query (each is scaled by `D^2 > 0`, so its sign is the sign of
    /// the geometric quantity itself).
    pub(crate) fn sign_of(&self, q: Query) -> i8 {
        self.inputs.sign(q)
    }

    pub(crate) fn dir(&self, e: usize) -> Vector {
        self.polygon.edge_vector(e)
    }

    /// Foot of `x` on the line of edge `e` (object frame), f64.
    pub(crate) fn foot(&self, e: usize, x: &Point) -> Point {
        let (a, _) = self.polygon.edge(e);
        let d = self.dir(e);
        a + project_on(&(x - a), &d)
    }

    pub(crate) fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    pub(crate) fn w0(&self) -> Vector {
        self.w0
    }

    /// Exact: is the contact of `role` at pose 0 at the start (`false`) / end (`true`) vertex
    /// of its edge? Returns the sign of `(x - a).d` (start) or `(x - b).d` (end).
    pub(crate) fn side_at_zero(&self, role: Role, at_end: bool) -> i8 {
        // for a fixed contact (the foot of G on its line, in both modes) and for the tracker
        if at_end {
            self.sign_of(Query::FootFromEnd(role.which()))
        } else {
            self.sign_of(Query::FootFromStart(role.which()))
        }
    }
}

fn check_indices(
    polygon: &Polygon,
    fixed: [usize; 2],
    tracker: usize,
    opts: &GripOptions,
) -> Result<(usize, usize, usize)> {
    for (name, v) in [
        ("on_edge_tol", opts.on_edge_tol),
        ("angle_tol", opts.angle_tol),
    ] {
        if !(v >= 0.0 && v.is_finite()) {
            return Err(Error::InvalidInput(format!(
                "{name} must be a finite non-negative number, got {v}"
            )));
        }
    }
    let n = polygon.n();
    for (e, what) in [
        (fixed[0], "first fixed"),
        (fixed[1], "second fixed"),
        (tracker, "tracker"),
    ] {
        if e >= n {
            return Err(Error::InvalidGrip(format!(
                "{what} edge index {e} is out of range (the polygon has {n} edges)"
            )));
        }
    }
    let (i, j, k) = (fixed[0], fixed[1], tracker);
    if i == j {
        return Err(Error::InvalidGrip(format!(
            "the two fixed contacts are on the same edge {i}"
        )));
    }
    if k == i || k == j {
        return Err(Error::InvalidGrip(format!(
            "tracker edge {k} is also a fixed edge"
        )));
    }
    Ok((i, j, k))
}

/// Parallel fixed edges and the positive span of the three inward normals (exact).
fn check_edges(polygon: &Polygon, i: usize, j: usize, k: usize) -> Result<()> {
    let (ai, bi) = polygon.edge(i);
    let (aj, bj) = polygon.edge(j);
    let (ak, bk) = polygon.edge(k);
    if cross_sign(ai, bi, aj, bj) == 0 {
        return Err(Error::InvalidGrip(format!(
            "fixed edges {i} and {j} are parallel: no grip centre and no apex"
        )));
    }
    // inward normals perp(d) positively span iff det(d_i,d_j), det(d_j,d_k), det(d_k,d_i)
    // have one strict sign (det(perp a, perp b) = det(a, b))
    let s1 = cross_sign(ai, bi, aj, bj);
    let s2 = cross_sign(aj, bj, ak, bk);
    let s3 = cross_sign(ak, bk, ai, bi);
    if !(s1 == s2 && s2 == s3) {
        return Err(Error::InvalidGrip(format!(
            "the inward normals of edges {i}, {j}, {k} do not positively span the plane \
             (no equilibrium of three frictionless fingers)"
        )));
    }
    Ok(())
}

/// The edge parameter of the foot of the given centre on edge `e`: exactly in `[0, 1]`, or
/// within `tol` of it (then clamped); farther is an error.
fn clamped_foot(
    polygon: &Polygon,
    inputs: &Inputs,
    e: usize,
    which: Which,
    centre: &Point,
    tol: f64,
    what: &str,
) -> Result<f64> {
    let (a, b) = polygon.edge(e);
    let d = b - a;
    let s = per_len2_dot(&(centre - a), &d);
    let before = inputs.sign(Query::FootFromStart(which)) < 0;
    let after = inputs.sign(Query::FootFromEnd(which)) > 0;
    if !before && !after {
        return Ok(s.clamp(0.0, 1.0));
    }
    if (before && s >= -tol) || (after && s <= 1.0 + tol) {
        return Ok(if before { 0.0 } else { 1.0 });
    }
    Err(Error::InvalidGrip(format!(
        "the {what} foot of the grip centre ({}, {}) lies off edge {e} (edge parameter {s})",
        centre.x, centre.y
    )))
}

/// Validates a contact point on edge `e` and returns it with its exact representation.
fn make_contact(polygon: &Polygon, e: usize, p: Point, tol: f64, what: &str) -> Result<Contact> {
    if !(p.x.is_finite() && p.y.is_finite()) {
        return Err(Error::InvalidGrip(format!(
            "{what} contact ({}, {}) is not finite",
            p.x, p.y
        )));
    }
    let (a, b) = polygon.edge(e);
    if on_segment(&p, a, b) {
        return Ok(Contact {
            edge: e,
            point: p,
            exact: ExactPoint { base: p, s: 0.0 },
        });
    }
    match near_segment(&p, a, b, tol) {
        Ok((s, q)) => {
            // exactly representable ends stay exact
            let (base, s) = if s == 0.0 {
                (*a, 0.0)
            } else if s == 1.0 {
                (*b, 0.0)
            } else {
                (*a, s)
            };
            let point = if s == 0.0 { base } else { q };
            Ok(Contact {
                edge: e,
                point,
                exact: ExactPoint { base, s },
            })
        }
        Err((dist, allowed)) => Err(Error::InvalidGrip(format!(
            "{what} contact ({}, {}) is off edge {e}: its distance {dist:e} exceeds \
             on_edge_tol * |e| = {allowed:e}",
            p.x, p.y
        ))),
    }
}

/// `v.d / |d|^2`, computed as `(v/|d|).(d/|d|)`: no under- or overflow of `|d|^2` at
/// tiny or huge scales (a polygon scaled by 2^-1000 has the same grip parameters).
pub(crate) fn per_len2_dot(v: &Vector, d: &Vector) -> f64 {
    // the plain quotient where nothing under- or overflows (the same rounding as before)
    let l2 = d.norm_squared();
    let vd = v.dot(d);
    if l2.is_normal() && vd.is_finite() && (vd == 0.0 || vd.is_normal()) {
        return vd / l2;
    }
    // (v.u) / |d| with the unit u: no NaN from 0 * inf when d has a zero component
    let (u, l) = unit_and_len(d);
    v.dot(&u) / l
}

/// `det(v, d) / |d|^2`, computed as [`per_len2_dot`].
pub(crate) fn per_len2_det(v: &Vector, d: &Vector) -> f64 {
    let l2 = d.norm_squared();
    let vd = crate::geometry::det(v, d);
    if l2.is_normal() && vd.is_finite() && (vd == 0.0 || vd.is_normal()) {
        return vd / l2;
    }
    let (u, l) = unit_and_len(d);
    crate::geometry::det(v, &u) / l
}

/// The projection `d (v.d / |d|^2)` of `v` on the line of `d`: the plain formula where
/// nothing under- or overflows, else `u (v.u)` with the unit `u` (finite for a subnormal or
/// tiny `d`, whose parameter `v.d / |d|^2` overflows).
pub(crate) fn project_on(v: &Vector, d: &Vector) -> Vector {
    let l2 = d.norm_squared();
    let vd = v.dot(d);
    if l2.is_normal() && vd.is_finite() && (vd == 0.0 || vd.is_normal()) {
        let q = vd / l2;
        let p = d * q;
        // q itself can overflow (a far point on the line of a tiny edge)
        if q.is_finite() && p.x.is_finite() && p.y.is_finite() {
            return p;
        }
    }
    let u = unit(d);
    u * v.dot(&u)
}

/// The unit vector and the length of `d`, without under- or overflow.
fn unit_and_len(d: &Vector) -> (Vector, f64) {
    let m = d.x.abs().max(d.y.abs());
    if m == 0.0 || !m.is_finite() {
        return (*d, d.x.hypot(d.y));
    }
    let w = d / m;
    let lw = w.x.hypot(w.y);
    (w / lw, lw * m)
}

/// The unit vector of `v`, scaled by its largest component first (no under- or overflow);
/// `v` itself when it is zero or not finite.
fn unit(v: &Vector) -> Vector {
    let m = v.x.abs().max(v.y.abs());
    if m == 0.0 || !m.is_finite() {
        return *v;
    }
    let w = v / m;
    w / w.x.hypot(w.y)
}

/// A point `x` that is not exactly on the closed segment `[a, b]`: when its distance from
/// the segment is at most `tol * |b - a|`, the parameter `s` in `[0, 1]` and the point
/// `q = a + s (b - a)` of the segment closest to it; otherwise `Err((distance, tol * |b - a|))`.
///
/// Scale-safe: distances by `hypot` (a distance of `1e-170` does not underflow to 0 when
/// squared), and coordinates above `2^500` scaled by `2^-600` first (no overflow). With
/// `tol = 0` every such point is off (the caller has decided exactly that it is not on
/// the segment).
pub(crate) fn near_segment(
    x: &Point,
    a: &Point,
    b: &Point,
    tol: f64,
) -> std::result::Result<(f64, Point), (f64, f64)> {
    let m = [a.x, a.y, b.x, b.y, x.x, x.y]
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    // a power of two: the scaling is exact (no subnormal results at these magnitudes)
    let k = if m > 2f64.powi(500) {
        2f64.powi(-600)
    } else {
        1.0
    };
    let sc = |p: &Point| Point::new(p.x * k, p.y * k);
    let (a2, b2, x2) = (sc(a), sc(b), sc(x));
    let d = b2 - a2;
    let len = d.x.hypot(d.y);
    let r = x2 - a2;
    let mut s = per_len2_dot(&r, &d).clamp(0.0, 1.0);
    if s.is_nan() {
        s = 0.0;
    }
    let q2 = a2 + d * s;
    let off = x2 - q2;
    let dist = off.x.hypot(off.y);
    let allowed = tol * len;
    if tol > 0.0 && dist <= allowed {
        Ok((s, Point::new(q2.x / k, q2.y / k)))
    } else {
        Err((dist / k, allowed / k))
    }
}

#[cfg(test)]
pub(crate) mod testutil;

#[cfg(test)]
mod tests;
