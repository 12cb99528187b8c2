//! Criterion benches of the allocators (placeholder, filled in below).
fn main() {}
