//! The integration tests, one binary: each file of tests/ is a module.

mod parity;
