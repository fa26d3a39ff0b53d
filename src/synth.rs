//! The synthetic occlusion benchmark generator.
