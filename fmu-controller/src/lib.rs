//! BpvController.
