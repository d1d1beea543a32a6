//! Exact signs of sums of square roots (cycle feasibility, SPEC 5 "Exactness").
