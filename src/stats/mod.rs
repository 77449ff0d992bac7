//! Statistics of study results (SPEC §5).
