//! fmus
