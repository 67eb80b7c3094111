//! relieflab: the relief texture mapping workspace of A. Medić's 2009 thesis
//! (*Reljefne tehnike teksturiranja*, FER Zagreb), as GLSL 1.x shader pairs on a small
//! OpenGL 2-class harness.
//!
//! Layers, each calling only downward: [`gl`] → [`effect`] → [`assets`] → [`render`] →
//! the programs ([`offscreen`], [`cli`]).

pub mod assets;
pub mod bench;
pub mod cli;
pub mod effect;
pub mod figures;
pub mod files;
pub mod gl;
pub mod golden;
pub mod offscreen;
pub mod render;
pub mod viewer;
