//! Step graph, robust cycles and the verdict (SPEC 6).
