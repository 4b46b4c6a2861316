//! rslc
