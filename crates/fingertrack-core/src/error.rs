//! The one error type of the core: a documented variant per failure, each message naming
//! the bad value. The Python bindings map every variant to a `fingertrack.errors` class
//! (see [`Error::class_name`]).

use thiserror::Error as ThisError;

/// Every failure of the fingertrack core.
///
/// Indices in polygon errors are in the caller's own vertex numbering (the order the
/// vertices were passed in), so a message points at the row the user wrote.
#[derive(Debug, Clone, PartialEq, ThisError)]
pub enum Error {
    /// Fewer than three distinct vertices.
    #[error("polygon needs at least 3 vertices, got {got}")]
    TooFewVertices {
        /// How many (distinct) vertices were given.
        got: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("vertex {index} has a non-finite coordinate ({x}, {y})")]
    NonFiniteCoordinate {
        /// Input index of the vertex.
        index: usize,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
    },
    /// Two vertices coincide (other than a closing vertex equal to the first).
    #[error("vertices {first} and {second} are equal: ({x}, {y})")]
    DuplicateVertex {
        /// Input index of the first copy.
        first: usize,
        /// Input index of the second copy.
        second: usize,
        /// The repeated x coordinate.
        x: f64,
        /// The repeated y coordinate.
        y: f64,
    },
    /// Three consecutive vertices are collinear (a 180-degree vertex, or a spike).
    #[error("vertices {prev}, {index}, {next} are collinear (vertex {index} at ({x}, {y}) has a straight angle); pass merge_collinear=True to merge it")]
    CollinearVertices {
        /// Input index of the middle vertex.
        index: usize,
        /// Input index of the vertex before it.
        prev: usize,
        /// Input index of the vertex after it.
        next: usize,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
    },
    /// Two non-adjacent edges meet, or adjacent edges overlap.
    #[error("the boundary is not simple: edge {edge_a} and edge {edge_b} intersect or touch")]
    SelfIntersection {
        /// Input index of the first edge (edge k joins input vertices k and k+1).
        edge_a: usize,
        /// Input index of the second edge.
        edge_b: usize,
    },
    /// All vertices are collinear.
    #[error("polygon has zero area: all {n} vertices are collinear")]
    ZeroArea {
        /// Number of vertices.
        n: usize,
    },
    /// An argument has the wrong shape, type or value (not a polygon defect).
    #[error("{0}")]
    InvalidInput(String),
    /// A grip that cannot exist (contact off its edge, parallel fixed edges, ...).
    #[error("invalid grip: {0}")]
    InvalidGrip(String),
    /// A method that needs a convex polygon was given a non-convex one.
    #[error("method {method:?} needs a convex polygon; this one is not convex (use method=\"all_pairs\" or \"auto\")")]
    NotConvex {
        /// The method that was asked for.
        method: String,
    },
}

impl Error {
    /// The name of the `fingertrack.errors` class this error maps to.
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::Error;
    /// assert_eq!(Error::TooFewVertices { got: 2 }.class_name(), "TooFewVerticesError");
    /// ```
    pub fn class_name(&self) -> &'static str {
        match self {
            Error::TooFewVertices { .. } => "TooFewVerticesError",
            Error::NonFiniteCoordinate { .. } => "NonFiniteCoordinateError",
            Error::DuplicateVertex { .. } => "DuplicateVertexError",
            Error::CollinearVertices { .. } => "CollinearVerticesError",
            Error::SelfIntersection { .. } => "SelfIntersectionError",
            Error::ZeroArea { .. } => "ZeroAreaError",
            Error::InvalidInput(_) => "InvalidInputError",
            Error::InvalidGrip(_) => "InvalidGripError",
            Error::NotConvex { .. } => "NotConvexError",
        }
    }

    /// The batch error code of this error (SPEC 9: the error classes numbered in the order
    /// they are listed, 0 meaning no error).
    ///
    /// # Examples
    /// ```
    /// use fingertrack_core::Error;
    /// assert_eq!(Error::ZeroArea { n: 3 }.code(), 6);
    /// ```
    pub fn code(&self) -> u8 {
        match self {
            Error::TooFewVertices { .. } => 1,
            Error::NonFiniteCoordinate { .. } => 2,
            Error::DuplicateVertex { .. } => 3,
            Error::CollinearVertices { .. } => 4,
            Error::SelfIntersection { .. } => 5,
            Error::ZeroArea { .. } => 6,
            Error::InvalidInput(_) => 7,
            Error::InvalidGrip(_) => 8,
            Error::NotConvex { .. } => 9,
        }
    }
}

/// Result alias of the core.
pub type Result<T> = std::result::Result<T, Error>;
