//! Rust master over the fmi crate importer.
