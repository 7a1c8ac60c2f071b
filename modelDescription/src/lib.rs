//! Typed FMI 2.0 model description.
#![deny(missing_docs)]
