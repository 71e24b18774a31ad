//! Exact and empirical reference solutions used by tests, plots and reports.
