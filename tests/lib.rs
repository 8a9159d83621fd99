//! Integration tests of omni, one binary.
