//! The shader libraries and what rslc and the pipeline must agree on about
//! them (the RSL ABI, `rslc/ABI.md`): the WGSL runtime library's text
//! (`runtime`, from `wgsl/`), the hashes strings and source files are
//! passed by (`hash`), and the names and layouts both sides use (`abi`:
//! the ABI version, parameter words, context globals, standard spaces).
//! It depends on nothing: rslc and the pipeline both depend on it and not
//! on each other.

pub mod abi;
pub mod hash;
pub mod runtime;
