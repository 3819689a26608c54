//! Involute spur gear geometry.
