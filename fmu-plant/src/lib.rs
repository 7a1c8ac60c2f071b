//! BpvPlant.
