//! rslc: the RenderMan Shading Language (RSL) to WGSL compiler.
//!
//! The front end is a pipeline of small passes, each reporting into one
//! `diag::Diagnostics` sink so a run can show several errors:
//!
//! 1. `source`: every file of the compilation, with line tables.
//! 2. `lexer`: logos-based tokenizer producing spanned `token::Token`s.
//! 3. `pp`: C-style preprocessor over tokens (includes, macros,
//!    conditionals); tokens keep locations in the user's text.
//! 4. `parser`: chumsky grammar producing the spanned `ast`, with
//!    error recovery; `ast::number_exprs` gives expressions ids.
//! 5. `sema`: scopes, types, overloads (with return-type polymorphism),
//!    uniform/varying inference, shader globals and their access rules.
//!
//! `frontend` chains 1-4, `cli` is the `rslc` command, `ast_dump`
//! the text form used by the golden tests. `backend` lowers checked
//! shaders to WGSL (calling convention in `ABI.md`), validates it with naga
//! and writes bundles.
//!
//! rslc knows nothing of wgpu; naga is only used to validate emitted WGSL.
//!
//! The crate's surface is small: [`compile`] (files to a [`Bundle`] and
//! the [`Manifest`] the renderer reads), [`analyze`] (one file through the
//! stages as text: the golden tests' and tools' view), [`run_command`]
//! (the `rslc` command). Everything else is `pub(crate)`.

/// The compiler's version (the crate's).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

mod analysis;
pub(crate) mod ast;
pub(crate) mod ast_dump;
pub(crate) mod backend;
pub(crate) mod cli;
pub(crate) mod diag;
pub(crate) mod frontend;
pub(crate) mod lexer;
pub(crate) mod parser;
pub(crate) mod pp;
pub(crate) mod sema;
pub(crate) mod source;
pub(crate) mod span;
pub(crate) mod token;
pub(crate) mod visit;

pub use analysis::{analyze, Analysis, Stages};
pub use backend::bundle::{compile, Bundle, Compiled};
pub use backend::manifest::{
    compiler_version, Manifest, MessageEntry, ParamEntry, ShaderEntry, SourceEntry, TextureEntry,
    ABI_VERSION,
};
pub use backend::ShaderOut;
pub use cli::run as run_command;
pub use pp::{FsLoader, Loader, Options};
