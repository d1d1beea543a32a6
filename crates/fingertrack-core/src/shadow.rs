//! Edge shadows and the extended shadow polygon (Defs 3.1, 3.2; SPEC 4).
