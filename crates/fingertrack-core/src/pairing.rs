//! Pairing graphs (SPEC 5).
